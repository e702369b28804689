<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- A user's cluster, written by hand (issue 28): two cabinets of 32 dual-CPU nodes, each a
     Myrinet-2000-like star (the datasheet's 250 MB/s and about 7 us end to end, split over the
     two NICs), joined by one shared uplink of 125 MB/s (a gigabit-class trunk between the
     cabinets' switches) and 10 us. sortlast places processors on the hosts in natural name order:
     a-0 .. a-31, then b-0 .. b-31, so a 64-processor binary swap crosses the uplink in its first
     round only (the partners 32 apart). Costs: the Pentium III calibration, and Myrinet's MPI
     protocol (platforms/myrinet2000.toml's [mpi]), as sortlast.* properties of the root zone. -->
<platform version="4.1">
  <zone id="two-cabinets" routing="Full">
    <prop id="sortlast.calibration" value="../piii-1ghz.toml"/>
    <prop id="sortlast.mpi.overhead_s" value="3e-6"/>
    <prop id="sortlast.mpi.eager_threshold_bytes" value="16384"/>
    <prop id="sortlast.mpi.control_bytes" value="64"/>
    <cluster id="cabinet-a" prefix="a-" suffix="" radical="0-31" speed="1Gf" core="2"
             bw="250MBps" lat="3.5us" bb_bw="8GBps" bb_lat="0us" sharing_policy="SPLITDUPLEX"
             bb_sharing_policy="FATPIPE" router_id="switch-a"/>
    <cluster id="cabinet-b" prefix="b-" suffix="" radical="0-31" speed="1Gf" core="2"
             bw="250MBps" lat="3.5us" bb_bw="8GBps" bb_lat="0us" sharing_policy="SPLITDUPLEX"
             bb_sharing_policy="FATPIPE" router_id="switch-b"/>
    <link id="uplink" bandwidth="125MBps" latency="10us" sharing_policy="SHARED"/>
    <zoneRoute src="cabinet-a" dst="cabinet-b" gw_src="switch-a" gw_dst="switch-b">
      <link_ctn id="uplink"/>
    </zoneRoute>
  </zone>
</platform>
