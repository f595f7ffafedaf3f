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
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
