<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration for talking to swap on the same host without multicast
  (CYCLONEDDS_URI=file://<this file>). It mirrors swap's default participant profile
  (config/dds/swap_profiles.xml, swap_participant), whose discovery reaches 127.0.0.1 by unicast:

  - Interfaces: loopback, to reach swap's processes at 127.0.0.1, and the host's main interface,
    because Fast DDS announces its unicast locators on the host's non-loopback addresses only
    (here 192.0.2.2): with lo alone Cyclone finds swap's participants but drops them
    ("no unicast address") and nothing matches.
  - No multicast: discovery is unicast, to 127.0.0.1 on the discovery ports of participant
    indices 0..63 (swap's processes take participant ids 0..59 from their pid).
  - ParticipantIndex auto: Cyclone takes a free index, so its own discovery port is one that
    swap's initial peers (127.0.0.1, maxInitialPeersRange 64) probe too.

  Where multicast works, Cyclone's defaults (no CYCLONEDDS_URI) find swap as well, over SPDP
  multicast on 239.255.0.1.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
