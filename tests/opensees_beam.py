"""Run as a script (python tests/opensees_beam.py > modes.json): the simply supported beam of
tests/test_crossing.py in OpenSees (40 elastic beam-column elements, lumped masses), its first
12 modes written as JSON (x, f, phi mass-normalised, m). Not a test module: tests/test_exchange.py
runs it in a subprocess, where the loader finds the OpenSees build's own libraries."""

import json
import sys

import numpy as np
import openseespy.opensees as ops

EI, MASS, L, N, NM = 1e10, 1e4, 30.0, 40, 12
E = 1e10
I = EI / E
A = 1e4  # axial modes far above the bending ones
ops.wipe()
ops.model("basic", "-ndm", 3, "-ndf", 6)
x = np.linspace(0, L, N + 1)
for i, xi in enumerate(x):
    ops.node(i + 1, float(xi), 0.0, 0.0)
    m = MASS * L / N * (0.5 if i in (0, N) else 1.0)
    ops.mass(i + 1, m, m, m, 0.0, 0.0, 0.0)
    ops.fix(i + 1, 1 if i == 0 else 0, 1, 1 if i in (0, N) else 0, 1, 0, 1)
ops.geomTransf("Linear", 1, 0.0, 1.0, 0.0)
for i in range(N):
    ops.element("elasticBeamColumn", i + 1, i + 1, i + 2, A, E, E / 2.6, 2 * I, I, I, 1)
lam = ops.eigen("-fullGenLapack", NM)
phi = np.zeros((N + 1, 6, NM))
for k in range(NM):
    for i in range(N + 1):
        phi[i, :, k] = ops.nodeEigenvector(i + 1, k + 1)
m = np.array([MASS * L / N * (0.5 if i in (0, N) else 1.0) for i in range(N + 1)])
for k in range(NM):  # mass-normalise (the lumped masses act on the translations only)
    phi[:, :, k] /= np.sqrt(np.sum(m * (phi[:, 0, k] ** 2 + phi[:, 1, k] ** 2 + phi[:, 2, k] ** 2)))
json.dump({"x": x.tolist(), "f": (np.sqrt(lam) / 2 / np.pi).tolist(), "phi": phi.tolist(), "m": m.tolist()}, sys.stdout)
