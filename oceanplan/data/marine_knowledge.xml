<?xml version="1.0" encoding="utf-8"?>
<!--
  Marine knowledge f_c for the LLM planner (the paper's "augmenting XML file").
  It states facts about the ocean, never how to run a mission.
  target/@name is a `target` object of the PDDL domain; synonym lists the words people use for it;
  hint/@where is the kind of place the hint points to, matched against what perception describes;
  landscape lists the seabed kinds the vehicle may see (their mean match is the prior of an unseen area);
  other lists things found in the ocean that are not targets, so a command about them is not
  mistaken for the nearest target.
  target/@sonar_pd is how often a downward multibeam passing over one marks it as standing off the
  seabed (measured on development worlds by benchmarks/bench_sonar.py): a wreck stands metres high,
  a reef's corals a metre or two, a glider is a slender body in the water column.
  target/perception holds what the embedded detector and the reference renderer need of the class
  (oceanplan/perception/classes.py lists every attribute and its default): close_m, the distance within
  which it is 'close'; prior, how often a pixel shows it; smooth_px, neighbours its colour scores are
  averaged over; min_area and min_fill, a detection's least frame share and box fill without the
  verifier; part_of, the bigger classes it may be a part of in an image (CLASS:SHARE of the ring around
  it); view_range_m and aim_m, where make_references renders its views from; references, a folder of
  its own reference images (relative to this file; default: the configured references folder).
-->
<marine_knowledge>
  <target name="warship" label="warship" sonar_pd="0.85">
    <description>A naval ship that sank or was aborted; it lies still on the seabed as a wreck</description>
    <synonym>shipwreck</synonym>
    <synonym>wreck</synonym>
    <synonym>aborted warship</synonym>
    <synonym>sunken ship</synonym>
    <synonym>vessel</synonym>
    <synonym>ship</synonym>
    <synonym>battleship</synonym>
    <hint where="dark deep seabed or canyon">warships and wrecks lie on the dark deep seabed and at the bottom of canyons</hint>
    <hint where="deeper seabed">on a continental slope the seabed deepens toward a canyon's axis over hundreds of metres, and wrecks settle at the bottom</hint>
    <!-- grey like far seabed: the rarest prior, its scores averaged over 3x3 neighbours; a 36 m wreck within
         the visibility range is never a speck and fills its box, while grey specks strewn over far seabed do not -->
    <perception close_m="10" prior="0.005" smooth_px="3" min_area="0.006" min_fill="0.12" view_range_m="12 34" aim_m="2.5"/>
  </target>
  <target name="glider" label="glider" sonar_pd="0.1">
    <description>An underwater glider, a slender winged robot that drifts through the water column collecting data</description>
    <synonym>underwater glider</synonym>
    <synonym>AUV glider</synonym>
    <synonym>ocean glider</synonym>
    <synonym>sea glider</synonym>
    <hint where="near a shipwreck or warship">gliders are often deployed near wrecks and ships to monitor them</hint>
    <hint where="above a coral reef">gliders survey coral reefs from the water above them</hint>
    <!-- a wreck's rust and a reef's orange blobs are glider-coloured: a glider is a part of a reef it touches,
         and of a wreck only when mostly enclosed by it (Mission 2 shows one beside the warship); its origin is its axis -->
    <perception close_m="4" prior="0.15" part_of="coral_reef:0 warship:0.12" view_range_m="2.5 25" aim_m="0"/>
  </target>
  <target name="coral_reef" label="coral reef" sonar_pd="0.3">
    <description>A living reef built by corals, colourful and rough, rising from the seabed</description>
    <synonym>reef</synonym>
    <synonym>coral</synonym>
    <synonym>corals</synonym>
    <hint where="bright shallow plain with ample sunlight">coral reefs grow on bright shallow plains with ample sunlight</hint>
    <hint where="shallower seabed">reefs grow where the seabed rises into sunlit shallows</hint>
    <!-- a glider's shaded tail and a wreck's rust are reef-coloured: of a reef and a glider that touch only the bigger is reported -->
    <perception close_m="6" prior="0.03" part_of="glider:0 warship:0" view_range_m="4 29" aim_m="1"/>
  </target>

  <landscape kind="bright plain">a flat sandy seabed in shallow, sunlit water</landscape>
  <landscape kind="dark rocky hill">a rocky rise of the seabed in dim water</landscape>
  <landscape kind="narrow canyon">a deep cut in the seabed with steep dark walls</landscape>

  <other>submarine</other>
  <other>fish</other>
  <other>whale</other>
  <other>shark</other>
  <other>dolphin</other>
  <other>turtle</other>
  <other>octopus</other>
  <other>jellyfish</other>
  <other>diver</other>
  <other>buoy</other>
  <other>pipeline</other>
  <other>cable</other>
  <other>anchor</other>
  <other>kelp</other>
  <other>rock</other>
  <other>airplane</other>
  <other>treasure</other>
  <other>mine</other>
  <other>seaweed</other>
  <other>seagrass</other>
  <other>crab</other>
  <other>lobster</other>
  <other>seal</other>
  <other>oil rig</other>
  <other>car</other>
  <other>shipping container</other>
  <other>fishing net</other>
  <other>aircraft</other>
</marine_knowledge>
