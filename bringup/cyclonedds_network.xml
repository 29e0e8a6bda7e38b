<?xml version="1.0" encoding="UTF-8"?>
<!-- Components on several machines (docs/pipeline.md, "On several machines"): participants
     discover each other by multicast on the interface $NBV_DDS_INTERFACE (default eth0), as on
     one LAN or VLAN; tested across network namespaces joined by a bridge (tests/multi_host_test.cc).
     Where multicast does not pass, set AllowMulticast to false, add <ParticipantIndex>auto</...>,
     <MaxAutoParticipantIndex>60</...> and one <Peer Address="..."/> per host under <Peers>.
     Lease and announcement: a host cut off for longer than LeaseDuration is forgotten and
     found again within SPDPInterval of its return; the workers' own leases (mesh_oracle
     lease_s) decide who labels what in the meantime. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="${NBV_DDS_INTERFACE:-eth0}"/></Interfaces>
      <AllowMulticast>true</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <LeaseDuration>10 s</LeaseDuration>
      <SPDPInterval>1 s</SPDPInterval>
      <Tag>${NBV_DDS_TAG:-}</Tag>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="64MiB"/>
      <Watermarks><WhcHigh>64MiB</WhcHigh></Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
