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

import adcs_names as names

_T, root = names.topic, names.absolute  # the topics at the root namespace
# The nodes' caller ids.
TRUTH, GYRO, STAR_TRACKER, ESTIMATOR, MODE_MANAGER, ALLOCATOR = ("/" + n for n in (
    names.node.TRUTH_DYNAMICS, names.node.GYRO, names.node.STAR_TRACKER, names.node.ESTIMATOR,
    names.node.MODE_MANAGER, names.node.ALLOCATOR))

EXPECTED_TYPES = {
    root(_T.CLOCK): "rosgraph_msgs/Clock",
    root(_T.TRUTH_STATE): "cubesat_adcs/TruthState",
    root(_T.DISTURBANCES): "cubesat_adcs/Disturbances",
    root(_T.GYRO): "sensor_msgs/Imu",
    root(_T.STAR_TRACKER): "cubesat_adcs/StarTrackerMeasurement",
    root(_T.WHEELS): "cubesat_adcs/WheelMeasurement",
    root(_T.ATTITUDE): "cubesat_adcs/AttitudeEstimate",
    root(_T.TORQUE_COMMAND): "cubesat_adcs/TorqueCommand",
    root(_T.MODE): "cubesat_adcs/ModeStatus",
    root(_T.FAULTS): "cubesat_adcs/FaultStatus",
    root(_T.ALLOCATION): "cubesat_adcs/ActuationRecord",
    root(_T.ACTUATOR_COMMAND): "cubesat_adcs/ActuatorCommand",
    root(_T.APPLIED_COMMAND): "cubesat_adcs/ActuationRecord",
    root(_T.MISSION_STATUS): "cubesat_adcs/MissionStatus",
    root(_T.DIAGNOSTICS): "diagnostic_msgs/DiagnosticArray",
}
PUBLISHER = {
    root(_T.CLOCK): TRUTH,
    root(_T.TRUTH_STATE): TRUTH,
    root(_T.WHEELS): TRUTH,
    root(_T.GYRO): GYRO,
    root(_T.STAR_TRACKER): STAR_TRACKER,
    root(_T.ATTITUDE): ESTIMATOR,
    root(_T.TORQUE_COMMAND): MODE_MANAGER,
    root(_T.MODE): MODE_MANAGER,
    root(_T.FAULTS): ESTIMATOR,
    root(_T.ALLOCATION): ALLOCATOR,
    root(_T.ACTUATOR_COMMAND): ALLOCATOR,
    root(_T.APPLIED_COMMAND): TRUTH,
    root(_T.MISSION_STATUS): TRUTH,
}
FLIGHT_SOFTWARE = [ESTIMATOR, MODE_MANAGER, ALLOCATOR]
SIM_PREFIX = root(_T.TRUTH_STATE).rsplit("/", 1)[0] + "/"  # /sim/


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
            if topic.startswith(SIM_PREFIX):
                for node in FLIGHT_SOFTWARE:
                    self.assertNotIn(node, nodes, "%s subscribes to %s" % (node, topic))
        # ... and does read its sensors
        subs = {t: nodes for t, nodes in self.subs}
        self.assertIn(ESTIMATOR, subs.get(root(_T.GYRO), []))
        self.assertIn(ESTIMATOR, subs.get(root(_T.STAR_TRACKER), []))
        self.assertIn(MODE_MANAGER, subs.get(root(_T.ATTITUDE), []))
        self.assertIn(ALLOCATOR, subs.get(root(_T.TORQUE_COMMAND), []))
        # ... and only the flight software's own record of its command, never the hardware
        # command (actuators/command) read back; the fault verdicts from their one owner.
        self.assertIn(ESTIMATOR, subs.get(root(_T.ALLOCATION), []))
        self.assertNotIn(ESTIMATOR, subs.get(root(_T.ACTUATOR_COMMAND), []))
        for node in (MODE_MANAGER, ALLOCATOR):
            self.assertIn(node, subs.get(root(_T.FAULTS), []))

    def test_services(self):
        import rosservice
        expected = {
            names.absolute(names.service.SET_MODE): "cubesat_adcs/SetMode",
            names.absolute(names.service.GET_STATUS): "cubesat_adcs/GetStatus",
            names.absolute(names.service.INJECT_FAULT): "cubesat_adcs/InjectFault",
        }
        for name, srv_type in expected.items():
            rospy.wait_for_service(name, timeout=30.0)
            self.assertEqual(rosservice.get_service_type(name), srv_type, name)

    def test_lockstep_rates_in_sim_time(self):
        from cubesat_adcs.msg import ActuatorCommand, TruthState
        stamps = {"state": [], "command": []}
        rospy.Subscriber(root(_T.TRUTH_STATE), TruthState,
                         lambda m: stamps["state"].append(m.header.stamp.to_sec()))
        rospy.Subscriber(root(_T.ACTUATOR_COMMAND), ActuatorCommand,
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
