"""The generated Python message serialises and deserialises to the same values."""
import io
import unittest

from skater_msgs.msg import InertiaCoefficients


class TestMsgs(unittest.TestCase):
    def test_round_trip(self):
        k = InertiaCoefficients(mode=InertiaCoefficients.MODE_PINNED, k11=1.5, k12=-0.25, k13=0.0,
                                k22=2.0, k23=-0.25, k33=1.5)
        b = io.BytesIO()
        k.serialize(b)
        self.assertEqual(len(b.getvalue()), 4 + 6 + 6 * 8)
        r = InertiaCoefficients()
        r.deserialize(b.getvalue())
        self.assertEqual(r.mode, "pinned")
        self.assertEqual((r.k11, r.k12, r.k22), (1.5, -0.25, 2.0))
