<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for PX4's default agent profile (UXRCE_DDS_PTCFG = 0): the agent's Fast DDS
     participant announces itself by multicast SPDP (239.255.0.1) on the machine's interfaces and
     listens on their unicast addresses, never on loopback alone; so insd takes the machine's
     network interface (the one Cyclone rates best: wired before wireless) with multicast
     discovery. Same sizing as cyclonedds-loopback.xml for a 512 MB board under mlockall. Name the
     interface (<NetworkInterface name="wlan0" />) if the board has several. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" />
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
    </Discovery>
    <Sizing>
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
      <ReceiveBufferChunkSize>64KiB</ReceiveBufferChunkSize>
    </Sizing>
    <Internal>
      <MultipleReceiveThreads>false</MultipleReceiveThreads>
    </Internal>
  </Domain>
</CycloneDDS>
