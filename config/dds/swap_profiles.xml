<?xml version="1.0" encoding="UTF-8" ?>
<!--
  swap's DDS profiles: the one source of truth for transport and QoS (see README.md here).
  Code names a QoS class per topic (common/dds/topics.hpp) and creates "<class>_writer" /
  "<class>_reader" from this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
        <transport_descriptors>
            <!-- Same-host traffic. 32 MiB so that 1 MB samples (clouds, map snapshots) do not
                 wait for buffers: the 512 KiB default costs ~14 ms per 1 MB sample. -->
            <transport_descriptor>
                <transport_id>swap_shm</transport_id>
                <type>SHM</type>
                <segment_size>33554432</segment_size>
                <port_queue_capacity>1024</port_queue_capacity>
            </transport_descriptor>
            <!-- UDP for discovery without multicast and for other hosts. maxInitialPeersRange
                 bounds how many participants per host the initial peers reach: the default of
                 4 misses the 5th and later processes on a host. -->
            <!-- UDP between hosts: sends never block, so an unreachable host cannot stall a writer
                 (a dropped datagram is repaired by the reliable protocol). -->
            <transport_descriptor>
                <transport_id>swap_udp_link</transport_id>
                <type>UDPv4</type>
                <maxInitialPeersRange>64</maxInitialPeersRange>
                <sendBufferSize>4194304</sendBufferSize>
                <receiveBufferSize>4194304</receiveBufferSize>
                <non_blocking_send>true</non_blocking_send>
            </transport_descriptor>
            <transport_descriptor>
                <transport_id>swap_udp</transport_id>
                <type>UDPv4</type>
                <maxInitialPeersRange>64</maxInitialPeersRange>
                <sendBufferSize>4194304</sendBufferSize>
                <receiveBufferSize>4194304</receiveBufferSize>
            </transport_descriptor>
        </transport_descriptors>

        <!-- Default: every process on one host (robot, simulation, tests). Discovers over localhost unicast and, where allowed, multicast. -->
        <participant profile_name="swap_participant">
            <rtps>
                <builtin>
                    <discovery_config>
                        <leaseDuration><sec>10</sec><nanosec>0</nanosec></leaseDuration>
                        <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
                    </discovery_config>
                <initialPeersList>
                    <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                    <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
                </initialPeersList>
                </builtin>
                <userTransports><transport_id>swap_shm</transport_id><transport_id>swap_udp</transport_id></userTransports>
                <useBuiltinTransports>false</useBuiltinTransports>
            </rtps>
        </participant>

        <!-- Robot and ground station on two hosts. Discovery by unicast: the other host's addresses
             come from $SWAP_DDS_PEERS (comma-separated, set in /etc/swap/swap.env) and are added to
             the initial peers by swap's participant code. No multicast peer: discovery between
             the hosts needs no multicast (SWAP_DDS_PEERS is required). The 30 s participant lease rides out a link
             outage without unmatching, so reliable link topics (reliable_link) repair it. -->
        <!-- The robot: sensors (or the simulator), mapping, planner, supervisor. -->
        <participant profile_name="swap_robot">
            <rtps>
                <builtin>
                    <discovery_config>
                        <leaseDuration><sec>30</sec><nanosec>0</nanosec></leaseDuration>
                        <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
                    </discovery_config>
                <initialPeersList>
                    <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                </initialPeersList>
                </builtin>
                <userTransports><transport_id>swap_shm</transport_id><transport_id>swap_udp_link</transport_id></userTransports>
                <useBuiltinTransports>false</useBuiltinTransports>
            </rtps>
        </participant>

        <!-- The ground station: meshing and the ground tools. -->
        <participant profile_name="swap_ground">
            <rtps>
                <builtin>
                    <discovery_config>
                        <leaseDuration><sec>30</sec><nanosec>0</nanosec></leaseDuration>
                        <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
                    </discovery_config>
                <initialPeersList>
                    <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                </initialPeersList>
                </builtin>
                <userTransports><transport_id>swap_shm</transport_id><transport_id>swap_udp_link</transport_id></userTransports>
                <useBuiltinTransports>false</useBuiltinTransports>
            </rtps>
        </participant>

        <!-- Earlier name of the two-host profile, kept for existing swap.env files. -->
        <!-- Same as swap_robot. -->
        <participant profile_name="swap_participant_two_hosts">
            <rtps>
                <builtin>
                    <discovery_config>
                        <leaseDuration><sec>30</sec><nanosec>0</nanosec></leaseDuration>
                        <leaseAnnouncement><sec>2</sec><nanosec>0</nanosec></leaseAnnouncement>
                    </discovery_config>
                <initialPeersList>
                    <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                </initialPeersList>
                </builtin>
                <userTransports><transport_id>swap_shm</transport_id><transport_id>swap_udp_link</transport_id></userTransports>
                <useBuiltinTransports>false</useBuiltinTransports>
            </rtps>
        </participant>

        <!-- Fast DDS's own defaults (built-in UDP + 512 KiB shared memory), for benchmarks only. -->
        <participant profile_name="fastdds_builtin_defaults">
            <rtps>
                <builtin>
                    <initialPeersList>
                        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                        <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
                    </initialPeersList>
                </builtin>
            </rtps>
        </participant>

        <data_writer profile_name="best_effort_latest_writer">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
            </topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="best_effort_latest_reader">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
            </topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <!-- PX4's DDS interface (the Micro XRCE-DDS Agent): every PX4 endpoint is best effort.
             px4_out: PX4 -> companion (fmu/out/*; PX4 writes transient local, a volatile reader
             matches it and gets no stale history); px4_in: companion -> PX4 (fmu/in/*, PX4 reads
             best effort volatile). swap_vehicle_px4 uses them, and swap_sim's PX4 emulation
             with the roles swapped. -->
        <data_writer profile_name="px4_out_writer">
            <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>TRANSIENT_LOCAL</kind></durability>
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="px4_out_reader">
            <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>
        <data_writer profile_name="px4_in_writer">
            <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="px4_in_reader">
            <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
            <qos>
                <reliability><kind>BEST_EFFORT</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <data_writer profile_name="reliable_stream_writer">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="reliable_stream_reader">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <data_writer profile_name="reliable_queue_writer">
            <topic>
                <historyQos><kind>KEEP_ALL</kind></historyQos>
                <resourceLimitsQos><max_samples>64</max_samples><max_instances>1</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind><max_blocking_time><sec>2</sec><nanosec>0</nanosec></max_blocking_time></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="reliable_queue_reader">
            <topic>
                <historyQos><kind>KEEP_ALL</kind></historyQos>
                <resourceLimitsQos><max_samples>64</max_samples><max_instances>1</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <!-- Crosses the robot -> ground station link: reliable, but the writer never blocks. It keeps
             the last 300 samples (30 s of a 10 Hz lidar) for retransmission, so a link outage shorter
             than that and the participant lease loses nothing; a longer one drops the oldest. -->
        <data_writer profile_name="reliable_link_writer">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>300</depth></historyQos>
                <resourceLimitsQos><max_samples>300</max_samples><max_instances>1</max_instances><max_samples_per_instance>300</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind><max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="reliable_link_reader">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>300</depth></historyQos>
                <resourceLimitsQos><max_samples>300</max_samples><max_instances>1</max_instances><max_samples_per_instance>300</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind></reliability>
                <durability><kind>VOLATILE</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <data_writer profile_name="reliable_latched_writer">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
                <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time></reliability>
                <durability><kind>TRANSIENT_LOCAL</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="reliable_latched_reader">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
                <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind></reliability>
                <durability><kind>TRANSIENT_LOCAL</kind></durability>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>

        <data_writer profile_name="heartbeat_writer">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
                <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec><nanosec>0</nanosec></max_blocking_time></reliability>
                <durability><kind>TRANSIENT_LOCAL</kind></durability>
                <liveliness>
                    <kind>AUTOMATIC</kind>
                    <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
                    <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
                </liveliness>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <times>
                <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
            </times>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="heartbeat_reader">
            <topic>
                <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
                <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
            </topic>
            <qos>
                <reliability><kind>RELIABLE</kind></reliability>
                <durability><kind>TRANSIENT_LOCAL</kind></durability>
                <liveliness>
                    <kind>AUTOMATIC</kind>
                    <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
                    <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
                </liveliness>
                <!-- No data sharing: a segment left by a killed process is reopened by a later
                     one that gets the same GUID, and Fast DDS 2.9.1 asserts (seen in CI). Only
                     small bounded types would use it; the SHM transport still carries the rest. -->
                <data_sharing><kind>OFF</kind></data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>
    </profiles>
</dds>
