<library path="lib/libadcs_floor">
  <class name="cubesat_adcs/FloorHop" type="adcs::floor::FloorHopNodelet" base_class_type="nodelet::Nodelet">
    <description>Middleware floor: answers ~in at once with a fresh message on ~out.</description>
  </class>
  <class name="cubesat_adcs/FloorDriver" type="adcs::floor::FloorDriverNodelet" base_class_type="nodelet::Nodelet">
    <description>Middleware floor: event-driven rounds through the hops, latency statistics.</description>
  </class>
</library>
