<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS (2.9) QoS profiles of pdrnav's live mode (docs/live.md). `pdrnav live`, `replay` and
  `console` load this file (or the one given with dds-profile), create their participant from
  "pdrnav" (or "pdrnav_loopback" with loopback; secure-participant.xml with secure), and each
  reader and writer from the profile named after its topic.
  Data sharing is off everywhere: it would bypass the network path between processes of one
  host, which is the path a site network uses.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- 4 MiB socket buffers: a node navigates on Fast DDS's receive thread, and a short stall
           of it must not drop datagrams (the OS default, ~208 KiB, is 15 ms of 800 walkers'
           batches; reliable QoS repairs a drop only at the next heartbeat, seconds later).
           Linux caps them at net.core.rmem_max / wmem_max (docs/live.md). -->
      <transport_descriptor>
        <transport_id>pdrnav_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <!-- One host only: tests cannot leak to, or be disturbed by, the network.
           Discovery there is unicast to the ports of participant ids 0..N-1 of the host; Fast
           DDS's N = 4 leaves two participants with ids >= 4 (a node, a console and a few
           replays on one host) unable to meet: 32. -->
      <transport_descriptor>
        <transport_id>pdrnav_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- A site network: UDPv4 on every interface, multicast discovery. Shared memory is off on
         purpose: it fails across containers and users. -->
    <participant profile_name="pdrnav">
      <rtps>
        <name>pdrnav</name>
        <builtin>
          <!-- 10 announcements 100 ms apart (Fast DDS: 5): a participant that starts on a
               busy host is met within a second, not at the next 3 s announcement. -->
          <discovery_config>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>pdrnav_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- One host: UDPv4 on 127.0.0.1, discovery by unicast to it (multicast does not go through
         the loopback-only transport). -->
    <participant profile_name="pdrnav_loopback">
      <rtps>
        <name>pdrnav_loopback</name>
        <builtin>
          <!-- 10 announcements 100 ms apart (Fast DDS: 5): a participant that starts on a
               busy host is met within a second, not at the next 3 s announcement. -->
          <discovery_config>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>pdrnav_udp_loopback</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Up to 4000 walkers (instances) per node on every topic.
         Footfalls: reliable, and kept (transient local) so a console that starts late, or restarts, gets every walker's whole track: 20000 per walker, 5.5 h at 1 footfall/s. -->
    <data_writer profile_name="footfalls_writer">
        <qos>
          <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec></lease_duration><announcement_period><sec>1</sec></announcement_period></liveliness>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>20000</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>80000000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>20000</max_samples_per_instance>
            <allocated_samples>256</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
        <data_reader profile_name="footfalls_reader">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec></lease_duration><announcement_period><sec>1</sec></announcement_period></liveliness>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>20000</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>80000000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>20000</max_samples_per_instance>
            <allocated_samples>256</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- Status: the latest per walker, once a period (live.status_period_s); the deadline (3 s) and the liveliness lease (3 s) let a console see a walker, or a whole node, fall silent. -->
    <data_writer profile_name="status_writer">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec></lease_duration><announcement_period><sec>1</sec></announcement_period></liveliness>
          <deadline><period><sec>3</sec></period></deadline>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>8000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>2</max_samples_per_instance>
            <allocated_samples>16</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
        <data_reader profile_name="status_reader">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>TRANSIENT_LOCAL</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
          <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>3</sec></lease_duration><announcement_period><sec>1</sec></announcement_period></liveliness>
          <deadline><period><sec>3</sec></period></deadline>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>8000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>2</max_samples_per_instance>
            <allocated_samples>16</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- IMU batches, reliable (the default): no sample is lost; the reader holds 256 batches a walker and the writer heartbeats every 20 ms, so a replay at full speed is not held up by acknowledgment round trips (3 s by default); a slow reader slows the writer (KEEP_ALL; a write waits up to 10 s for room), which is what a replay wants and a node on one host can afford. -->
    <data_writer profile_name="imu_writer">
        <qos>
          <reliability><kind>RELIABLE</kind><max_blocking_time><sec>10</sec></max_blocking_time></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_ALL</kind></historyQos>
          <resourceLimitsQos>
            <max_samples>4000</max_samples>
            <max_instances>4</max_instances>
            <max_samples_per_instance>1000</max_samples_per_instance>
            <allocated_samples>64</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
        <data_reader profile_name="imu_reader">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_ALL</kind></historyQos>
          <resourceLimitsQos>
            <max_samples>1024000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>256</max_samples_per_instance>
            <allocated_samples>64</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- IMU batches, best effort (imu-qos best-effort): a lost batch is a gap, never a stall; the node counts it (batch_seq). -->
    <data_writer profile_name="imu_best_effort_writer">
        <qos>
          <reliability><kind>BEST_EFFORT</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>32</max_samples>
            <max_instances>4</max_instances>
            <max_samples_per_instance>8</max_samples_per_instance>
            <allocated_samples>64</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
        <data_reader profile_name="imu_best_effort_reader">
        <qos>
          <reliability><kind>BEST_EFFORT</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>256000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>64</max_samples_per_instance>
            <allocated_samples>64</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- Commands: reliable, volatile (an old command must not replay on a node that starts later). -->
    <data_writer profile_name="commands_writer">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>400000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>100</max_samples_per_instance>
            <allocated_samples>16</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
        <data_reader profile_name="commands_reader">
        <qos>
          <reliability><kind>RELIABLE</kind></reliability>
          <durability><kind>VOLATILE</kind></durability>
          <data_sharing><kind>OFF</kind></data_sharing>
        </qos>
        <topic>
          <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
          <resourceLimitsQos>
            <max_samples>400000</max_samples>
            <max_instances>4000</max_instances>
            <max_samples_per_instance>100</max_samples_per_instance>
            <allocated_samples>16</allocated_samples>
          </resourceLimitsQos>
        </topic>
        <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
