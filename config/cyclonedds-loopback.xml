<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS confined to this machine: the loopback interface only, unicast discovery to
     localhost (lo has no MULTICAST flag on Linux, so SPDP goes to the well-known unicast ports of
     the first participant indices instead). Used by config/default.toml, the tests and the bench, so
     nothing insd publishes leaves the machine unless a config says so. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Dont look for peers on other addresses of the machine either. -->
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Each participant takes its own port pair; discovery probes indices 0..MaxAuto. -->
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <!-- Announce every 5 s instead of Cyclone's 30 s: a participant whose first unicast SPDP was
           lost (a busy receiver) is found within seconds; 21 small packets per 5 s on loopback. -->
      <SPDPInterval>5 s</SPDPInterval>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <!-- Sized for a 512 MB board under mlockall, where whatever Cyclone reserves is resident and
         locked whole: one receive thread instead of one per socket, and a receive buffer pool of
         256 KiB instead of 1 MiB per thread. insd publishes small samples (the largest,
         insd_diagnostics, is a few kB) and receives only discovery and acknowledgements. -->
    <Sizing>
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
      <ReceiveBufferChunkSize>64KiB</ReceiveBufferChunkSize>
    </Sizing>
    <Internal>
      <MultipleReceiveThreads>false</MultipleReceiveThreads>
    </Internal>
  </Domain>
</CycloneDDS>
