#!/usr/bin/env python3
"""Interface test of the running graph (rostest): every node's topics have the documented
types and publishers, the flight-software nodes subscribe to no sim/* topic (checked from
the master), and the lockstep topics tick at one message per control period of sim time."""
import sys
import time
import unittest

import rosgraph
import rospy
import rostest

EXPECTED_TYPES = {
    "/clock": "rosgraph_msgs/Clock",
    "/sim/state": "cubesat_adcs/TruthState",
    "/sim/disturbances": "cubesat_adcs/Disturbances",
    "/sensors/gyro": "sensor_msgs/Imu",
    "/sensors/star_tracker": "cubesat_adcs/StarTrackerMeasurement",
    "/sensors/wheels": "cubesat_adcs/WheelMeasurement",
    "/fsw/attitude": "cubesat_adcs/AttitudeEstimate",
    "/fsw/torque_command": "cubesat_adcs/TorqueCommand",
    "/fsw/mode": "cubesat_adcs/ModeStatus",
    "/fsw/faults": "cubesat_adcs/FaultStatus",
    "/fsw/allocation": "cubesat_adcs/ActuationRecord",
    "/actuators/command": "cubesat_adcs/ActuatorCommand",
    "/sim/applied_command": "cubesat_adcs/ActuationRecord",
    "/sim/mission_status": "cubesat_adcs/MissionStatus",
    "/diagnostics": "diagnostic_msgs/DiagnosticArray",
}
PUBLISHER = {
    "/clock": "/truth_dynamics",
    "/sim/state": "/truth_dynamics",
    "/sensors/wheels": "/truth_dynamics",
    "/sensors/gyro": "/gyro",
    "/sensors/star_tracker": "/star_tracker",
    "/fsw/attitude": "/estimator",
    "/fsw/torque_command": "/mode_manager",
    "/fsw/mode": "/mode_manager",
    "/fsw/faults": "/estimator",
    "/fsw/allocation": "/allocator",
    "/actuators/command": "/allocator",
    "/sim/applied_command": "/truth_dynamics",
    "/sim/mission_status": "/truth_dynamics",
}
FLIGHT_SOFTWARE = ["/estimator", "/mode_manager", "/allocator"]


class Interfaces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("interface_check")
        cls.master = rosgraph.Master("/interface_check")
        deadline = time.time() + 120.0
        while time.time() < deadline:
            types = dict(cls.master.getTopicTypes())
            if all(t in types for t in EXPECTED_TYPES):
                break
            time.sleep(0.5)
        cls.types = dict(cls.master.getTopicTypes())
        cls.pubs, cls.subs, _ = cls.master.getSystemState()

    def test_topic_types(self):
        for topic, msg_type in EXPECTED_TYPES.items():
            self.assertEqual(self.types.get(topic), msg_type, topic)

    def test_publishers(self):
        pubs = {t: nodes for t, nodes in self.pubs}
        for topic, node in PUBLISHER.items():
            self.assertIn(node, pubs.get(topic, []), "%s is not published by %s" % (topic, node))

    def test_flight_software_never_reads_the_simulator(self):
        for topic, nodes in self.subs:
            if topic.startswith("/sim/"):
                for node in FLIGHT_SOFTWARE:
                    self.assertNotIn(node, nodes, "%s subscribes to %s" % (node, topic))
        # ... and does read its sensors
        subs = {t: nodes for t, nodes in self.subs}
        self.assertIn("/estimator", subs.get("/sensors/gyro", []))
        self.assertIn("/estimator", subs.get("/sensors/star_tracker", []))
        self.assertIn("/mode_manager", subs.get("/fsw/attitude", []))
        self.assertIn("/allocator", subs.get("/fsw/torque_command", []))
        # ... and only the flight software's own record of its command, never the hardware
        # command (actuators/command) read back; the fault verdicts from their one owner.
        self.assertIn("/estimator", subs.get("/fsw/allocation", []))
        self.assertNotIn("/estimator", subs.get("/actuators/command", []))
        for node in ("/mode_manager", "/allocator"):
            self.assertIn(node, subs.get("/fsw/faults", []))

    def test_services(self):
        import rosservice
        expected = {
            "/fsw/set_mode": "cubesat_adcs/SetMode",
            "/fsw/get_status": "cubesat_adcs/GetStatus",
            "/sim/inject_fault": "cubesat_adcs/InjectFault",
        }
        for name, srv_type in expected.items():
            rospy.wait_for_service(name, timeout=30.0)
            self.assertEqual(rosservice.get_service_type(name), srv_type, name)

    def test_lockstep_rates_in_sim_time(self):
        from cubesat_adcs.msg import ActuatorCommand, TruthState
        stamps = {"state": [], "command": []}
        rospy.Subscriber("/sim/state", TruthState, lambda m: stamps["state"].append(m.header.stamp.to_sec()))
        rospy.Subscriber("/actuators/command", ActuatorCommand,
                         lambda m: stamps["command"].append(m.header.stamp.to_sec()))
        deadline = time.time() + 60.0
        while time.time() < deadline and len(stamps["state"]) < 200:
            time.sleep(0.1)
        for name in ("state", "command"):
            s = stamps[name]
            self.assertGreater(len(s), 100, name)
            steps = [round(b - a, 6) for a, b in zip(s, s[1:])]
            # One message per 0.1 s tick of sim time (a subscriber that joins late or lags
            # may see a longer step, never a shorter one or a repeated stamp).
            self.assertTrue(all(d >= 0.1 - 1e-6 for d in steps), name)
            self.assertGreater(steps.count(0.1), 0.9 * len(steps), name)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "interfaces", Interfaces, sys.argv)
