#!/usr/bin/python3
"""Writes the example's controller matrices A, B, C, D to inverse_compensator.mat (MATLAB Level 5,
uncompressed real double matrices, column-major), as MATLAB's save('-v7', ...) would hold them,
for readers without MATLAB. The design and its numbers are in README.md.

    write_mat.py [--kp 0.5] [--ki 60] [--out inverse_compensator.mat]
"""

import argparse
import struct
import time


def matrix_element(name, rows):
    """One miMATRIX element: flags (double, real), dimensions, name, real part (miDOUBLE)."""
    m, n = len(rows), len(rows[0])
    values = [rows[i][j] for j in range(n) for i in range(m)]  # column-major
    def element(dtype, payload):
        pad = (8 - len(payload) % 8) % 8
        return struct.pack("<II", dtype, len(payload)) + payload + b"\0" * pad
    body = element(6, struct.pack("<II", 6, 0))  # miUINT32 flags: class mxDOUBLE_CLASS (6)
    body += element(5, struct.pack("<ii", m, n))  # miINT32 dimensions
    body += element(1, name.encode())  # miINT8 name
    body += element(9, struct.pack("<%dd" % len(values), *values))  # miDOUBLE real part
    return struct.pack("<II", 14, len(body)) + body


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kp", type=float, default=0.5, help="feedback proportional gain (1)")
    p.add_argument("--ki", type=float, default=60.0, help="feedback integral gain (1/s)")
    p.add_argument("--out", default="inverse_compensator.mat")
    a = p.parse_args()
    # The SMC paper's nominal reduced plant (docs/model.md §6): G_pr(s) = A/(s^2 + b s + c) (1 + d s)/(1 + e s).
    A_, b, c, d, e = 53354.0, 221.64, 54290.0, 1.0595e-4, 2.1072e-2
    r = e / d
    # Inputs u = [x_d, v_d, a_d, x_m]; states [z (the (1+es)/(1+ds) filter), q (integral of x_d - x_m)].
    A = [[-1.0 / d, 0.0], [0.0, 0.0]]
    B = [[c / (A_ * d), b / (A_ * d), 1.0 / (A_ * d), 0.0], [1.0, 0.0, 0.0, -1.0]]
    C = [[1.0 - r, a.ki]]
    D = [[r * c / A_ + a.kp, r * b / A_, r / A_, -a.kp]]
    header = ("MATLAB 5.0 MAT-file, written by rths examples/blocks/write_mat.py on %s" % time.strftime("%Y-%m-%d")).encode()
    header = header.ljust(116, b" ") + b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"
    with open(a.out, "wb") as f:
        f.write(header)
        for name, m in (("A", A), ("B", B), ("C", C), ("D", D)):
            f.write(matrix_element(name, m))
    print("wrote %s (kp = %g, ki = %g 1/s)" % (a.out, a.kp, a.ki))


if __name__ == "__main__":
    main()
