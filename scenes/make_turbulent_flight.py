#!/usr/bin/env python3
"""Writes scenes/turbulent_flight.csv: the paper's approach with light-turbulence perturbations.

    /usr/bin/python3 scenes/make_turbulent_flight.py [--out scenes/turbulent_flight.csv]

141 poses at 20 Hz from (0, 80, 60) to (0, 45, 25), 0.25 m per frame in y and z, plus sums of
sinusoids on every component (amplitudes ~0.6 m and ~1.2 deg, periods 1.3-7 s): deterministic.
"""
import argparse
import math

AMP = [(0.35, 4.1, 0.0), (0.25, 1.7, 1.0)], [(0.3, 5.3, 0.4)], [(0.4, 3.1, 2.0), (0.2, 1.3, 0.3)], \
      [(0.8, 6.0, 0.5), (0.3, 2.1, 1.1)], [(0.6, 4.7, 2.2)], [(1.0, 7.0, 0.9), (0.4, 1.9, 0.2)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="scenes/turbulent_flight.csv")
    args = ap.parse_args()
    with open(args.out, "w") as f:
        f.write("x,y,z,psi,theta,phi\n")
        for k in range(141):
            t = k / 20.0
            base = [0.0, 80.0 - 0.25 * k, 60.0 - 0.25 * k, 0.0, 0.0, 0.0]
            pose = [b + sum(a * math.sin(2 * math.pi * t / p + ph) for a, p, ph in AMP[i])
                    for i, b in enumerate(base)]
            f.write(",".join(f"{v:.4f}" for v in pose) + "\n")


if __name__ == "__main__":
    main()
