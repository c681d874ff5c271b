"""The Python package wg2_ndo against the commands and the C library it wraps: a simulated log
replayed by wg2-replay and by Observer.estimate_log to the same bits, step() against estimate_log,
the certificate gate's refusals as exceptions, bad arguments as clear errors, the model's dynamics
against its own invariants, and handles freed in any order. Run by ctest twice: with numpy and with
WG2_NDO_NO_NUMPY=1 (lists). Environment: WG2_TEST_GAINS_JSON, the build's designed certificate."""

import csv
import gc
import json
import math
import os
import subprocess
import tempfile
import unittest

import wg2_ndo

GAINS = os.environ["WG2_TEST_GAINS_JSON"]


def column(values, j):
    """Column j of a samples x n result (numpy array or list of lists)."""
    return [row[j] for row in values]


def as_list(values):
    return [float(x) for x in values]


class Wg2Commands(unittest.TestCase):
    """A simulated log (wg2-simulate, no observer) and its replay (wg2-replay), made once."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="wg2_python_test_")
        cls.log = os.path.join(cls.tmp.name, "log.csv")
        cls.replayed = os.path.join(cls.tmp.name, "replayed.csv")
        subprocess.run([wg2_ndo.command("wg2-simulate"), "--duration", "3", "--torque-noise", "0.001",
                        "--seed", "3", "--out", cls.log], check=True, capture_output=True)
        subprocess.run([wg2_ndo.command("wg2-replay"), "--cert", GAINS, "--log", cls.log, "--out",
                        cls.replayed], check=True, capture_output=True)
        with open(cls.replayed, newline="") as f:
            rows = list(csv.reader(f))
        cls.header, cls.rows = rows[0], [[float(x) for x in row] for row in rows[1:]]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def replay_column(self, name):
        c = self.header.index(name)
        return [row[c] for row in self.rows]

    def test_estimate_log_is_wg2_replay_to_the_bit(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        run = obs.estimate_log(self.log)
        self.assertEqual(len(run.t), len(self.rows))
        self.assertEqual(as_list(run.t), self.replay_column("t"))
        for name, values in (("tau_d", run.tau_d_hat), ("tau_fri", run.tau_fri_hat),
                             ("tau_int", run.tau_int_hat)):
            for j in range(obs.dof):
                self.assertEqual(as_list(column(values, j)), self.replay_column(f"{name}{j + 1}"),
                                 f"{name}{j + 1}")
        self.assertEqual([float(s) for s in run.status], self.replay_column("fault"))
        self.assertGreater(max(abs(x) for x in column(run.tau_int_hat, 0)), 0.0)

    def test_arrays_give_what_the_file_gives(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        log = wg2_ndo.read_log(self.log, obs.dof)
        self.assertIn("tau_int1", log.extra)  # the simulation's truth
        from_file = obs.estimate_log(self.log)
        from_arrays = obs.estimate_log({"t": log.t, "q": log.q, "dq": log.dq, "tau": log.tau})
        from_tuple = obs.estimate_log(log)
        for a, b in ((from_file, from_arrays), (from_file, from_tuple)):
            self.assertEqual(as_list(column(a.tau_int_hat, 1)), as_list(column(b.tau_int_hat, 1)))
            self.assertEqual(as_list(a.status), as_list(b.status))

    def test_step_by_step_agrees_with_estimate_log(self):
        # step() runs the fixed-size real-time observer, estimate_log wg2-replay's Eigen::Dynamic
        # one: the same arithmetic up to the order Eigen sums in, so equal to ~1e-16 relative.
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        log = wg2_ndo.read_log(self.log, obs.dof)
        run = obs.estimate_log(log)
        scale = max(abs(x) for row in run.tau_int_hat for x in row)
        worst = 0.0
        for k in range(len(log.t)):
            est = obs.step(log.q[k], log.dq[k], log.tau[k], t=log.t[k])
            for a, b in zip(as_list(est.tau_int_hat), as_list(run.tau_int_hat[k])):
                worst = max(worst, abs(a - b))
            self.assertEqual(int(est.status), int(run.status[k]), k)
        self.assertLess(worst, 1e-12 * scale)
        self.assertIsInstance(est.status, wg2_ndo.Status)
        self.assertFalse(est.fault)

    def test_a_dropped_row_is_held_and_flagged_and_another_rate_refused(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        log = wg2_ndo.read_log(self.log, obs.dof)
        t = as_list(log.t)
        del t[100]  # a dropped row: the sample after it is held, as wg2-replay does
        q, dq, tau = (list(x[:100]) + list(x[101:]) for x in (log.q, log.dq, log.tau))
        est = obs.estimate_log({"t": t, "q": q, "dq": dq, "tau": tau})
        flagged = [k for k in range(len(t)) if int(est.status[k]) & int(wg2_ndo.Status.TIME_STEP_MISMATCH)]
        self.assertEqual(flagged, [100])
        with self.assertRaises(wg2_ndo.InputError) as caught:
            obs.estimate_log({"t": [2.0 * x for x in t], "q": q, "dq": dq, "tau": tau})
        self.assertIn("arrays: t:", str(caught.exception))
        self.assertIn("(500 Hz)", str(caught.exception))


class Refusals(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="wg2_python_test_")

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_refused_certificate_raises_with_the_gates_reasons(self):
        with open(GAINS) as f:
            certificate = json.load(f)
        certificate["rate_hz"] = 10.0  # the discrete-time hypothesis fails at 10 Hz
        tampered = os.path.join(self.tmp.name, "tampered.json")
        with open(tampered, "w") as f:
            json.dump(certificate, f)
        with self.assertRaises(wg2_ndo.CertificateRefused) as caught:
            wg2_ndo.Observer.from_files(None, tampered)
        self.assertTrue(any("discrete" in r for r in caught.exception.reasons),
                        caught.exception.reasons)
        self.assertIn(tampered, str(caught.exception))

    def test_unreadable_files_name_the_file(self):
        with self.assertRaises(wg2_ndo.InputError) as caught:
            wg2_ndo.Observer.from_files(None, "/nonexistent/gains.json")
        self.assertIn("/nonexistent/gains.json", str(caught.exception))
        with self.assertRaises(wg2_ndo.InputError) as caught:
            wg2_ndo.load_model("/nonexistent/model.yaml")
        self.assertIn("/nonexistent/model.yaml", str(caught.exception))
        bad_log = os.path.join(self.tmp.name, "bad.csv")
        with open(bad_log, "w") as f:
            f.write("t,q1,q2,dq1,dq2,tau1,tau2\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n")
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        with self.assertRaises(wg2_ndo.InputError) as caught:
            obs.estimate_log(bad_log)
        self.assertIn(f"{bad_log}:3: t: times must increase strictly", str(caught.exception))

    def test_bad_arguments_raise_clear_errors(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS, friction_form="original")
        with self.assertRaisesRegex(wg2_ndo.ArgumentError, "q must have 2 entries.*got 3 entries"):
            obs.step([0.0, 0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
        with self.assertRaisesRegex(TypeError, "dq must be a number or a sequence"):
            obs.step([0.0, 0.0], None, [0.0, 0.0])
        with self.assertRaisesRegex(TypeError, "tau must hold numbers, got str"):
            obs.step([0.0, 0.0], [0.0, 0.0], ["a", "b"])
        with self.assertRaisesRegex(TypeError, "t must be a number"):
            obs.step([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], t="now")
        with self.assertRaisesRegex(wg2_ndo.InputError, "friction_form.*'stribeck'"):
            wg2_ndo.Observer.from_files(None, GAINS, friction_form="stribeck")
        with self.assertRaisesRegex(TypeError, "certificate must be a path"):
            wg2_ndo.Observer.from_files(None, 42)
        with self.assertRaisesRegex(wg2_ndo.ArgumentError, "tau must be samples x 2"):
            obs.estimate_log({"t": [0.0, 0.001], "q": [[0, 0], [0, 0]], "dq": [[0, 0], [0, 0]],
                              "tau": [0, 0]})
        with self.assertRaisesRegex(wg2_ndo.ArgumentError, "the log has no 'dq'"):
            obs.estimate_log({"t": [0.0], "q": [[0, 0]], "tau": [[0, 0]]})
        model = wg2_ndo.load_model()
        with self.assertRaisesRegex(wg2_ndo.ArgumentError, r"q\[1\] must be finite, got nan"):
            model.M([0.0, float("nan")])
        obs.close()
        with self.assertRaisesRegex(wg2_ndo.ArgumentError, "the observer is closed"):
            obs.step([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])

    def test_nan_in_a_sample_is_a_flagged_glitch_that_holds_the_estimate(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        for _ in range(50):
            good = obs.step([0.1, -0.05], [0.0, 0.0], [0.01, 0.0])
        bad = obs.step([math.nan, -0.05], [0.0, 0.0], [0.01, 0.0])
        self.assertTrue(bad.status & wg2_ndo.Status.NON_FINITE_INPUT)
        self.assertTrue(bad.fault)
        self.assertEqual(as_list(bad.tau_int_hat), as_list(good.tau_int_hat))


class ModelDynamics(unittest.TestCase):
    def test_names_limits_and_the_wg2(self):
        model = wg2_ndo.load_model()
        self.assertEqual(model.dof, 2)
        self.assertEqual(len(model.joint_names), 2)
        self.assertEqual(model.joint_types, ["revolute", "revolute"])
        for limits in model.limits:
            self.assertLess(limits.q_min, limits.q_max)
            self.assertGreater(limits.dq_max, 0.0)
        self.assertEqual(model.rate_hz, 1000.0)

    def test_m_is_symmetric_positive_definite_and_c_is_its_christoffel_form(self):
        # C(q, dq) dq from M alone: c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) dq_j dq_k, with the
        # derivatives of M by central differences (an oracle independent of the library's C).
        model = wg2_ndo.load_model()
        n, h = model.dof, 1e-6
        for q, dq in (([0.3, -0.4], [0.7, -1.1]), ([-1.0, 0.6], [-0.2, 1.5])):
            m = [as_list(row) for row in model.M(q)]
            self.assertAlmostEqual(m[0][1], m[1][0], delta=1e-15 * abs(m[0][0]))
            self.assertGreater(m[0][0], 0.0)
            self.assertGreater(m[0][0] * m[1][1] - m[0][1] * m[1][0], 0.0)
            dm = []
            for k in range(n):
                up, down = list(q), list(q)
                up[k] += h
                down[k] -= h
                mu, md = model.M(up), model.M(down)
                dm.append([[(mu[i][j] - md[i][j]) / (2 * h) for j in range(n)] for i in range(n)])
            expected = [sum((dm[k][i][j] - 0.5 * dm[i][j][k]) * dq[j] * dq[k]
                            for j in range(n) for k in range(n)) for i in range(n)]
            got = as_list(model.C_dq(q, dq))
            for i in range(n):
                self.assertAlmostEqual(got[i], expected[i], delta=1e-7 * (1 + abs(expected[i])))

    def test_gravity_is_the_static_torque_the_observer_sees_at_rest(self):
        # At rest M ddq + C dq + G = tau + tau_d with no friction at dq = 0: the interaction estimate
        # converges (at the certified rate, e^-50 after 3 s) to G(q) - tau, with G from the model.
        model = wg2_ndo.load_model()
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        q = [0.2, -0.3]
        g = as_list(model.G(q))
        for tau in ([0.0, 0.0], [0.05, -0.02]):
            obs.reset()
            for _ in range(3000):
                est = obs.step(q, [0.0, 0.0], tau)
            for i in range(2):
                self.assertAlmostEqual(est.tau_int_hat[i], g[i] - tau[i], delta=1e-9)
        self.assertGreater(abs(g[0]) + abs(g[1]), 1e-3)  # gravity acts at this pose


class Lifetimes(unittest.TestCase):
    def test_handles_freed_in_any_order(self):
        for order in range(3):
            obs = wg2_ndo.Observer.from_files(None, GAINS)
            model = wg2_ndo.load_model()
            est = obs.step([0.1, 0.0], [0.0, 0.0], [0.0, 0.0])
            if order == 0:
                del obs, model
            elif order == 1:
                del model
                obs.close()
                obs.close()
                del obs
            else:
                with wg2_ndo.Observer.from_files(None, GAINS) as inner:
                    inner.step([0.1, 0.0], [0.0, 0.0], [0.0, 0.0])
                del obs
                model.close()
            gc.collect()
            self.assertEqual(len(est.tau_int_hat), 2)

    def test_results_are_numpy_arrays_when_numpy_is_there(self):
        obs = wg2_ndo.Observer.from_files(None, GAINS)
        est = obs.step([0.1, 0.0], [0.0, 0.0], [0.0, 0.0])
        if wg2_ndo.HAVE_NUMPY:
            import numpy
            self.assertIsInstance(est.tau_int_hat, numpy.ndarray)
            self.assertEqual(wg2_ndo.load_model().M([0.0, 0.0]).shape, (2, 2))
        else:
            self.assertIsInstance(est.tau_int_hat, tuple)
            self.assertIsInstance(wg2_ndo.load_model().M([0.0, 0.0]), list)


if __name__ == "__main__":
    unittest.main()
