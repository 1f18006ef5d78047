<?xml version="1.0" encoding="UTF-8"?>
<!-- Two hosts (node on the robot PC, policy on a GPU box), unicast only: each side names its own
     interface and the other side's address. Cyclone expands the variables from the environment:
       OPENRAL_DDS_INTERFACE  this host's interface towards the other (e.g. eth1)
       OPENRAL_DDS_PEER       the other host's address (e.g. 10.0.0.2)
     Discovery and data are UDP unicast to the peer; no multicast ever. Firewall: see docs/fleet.md
     ("Two hosts"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${OPENRAL_DDS_INTERFACE}" priority="default" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${OPENRAL_DDS_PEER}"/>
      </Peers>
    </Discovery>
    <Sizing>
      <!-- Each receive thread fills one buffer, message after message, then takes a new one and
           frees the old. Its pages become resident as it fills, so the RSS of a quiet thread climbs
           until its buffer is replaced: Cyclone's 1 MiB took over an hour at the node and looked
           like a leak (docs/benchmarks.md, "Memory over hours"); 256 KiB bounds the climb. -->
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
