"""The paper's Fig. 1: a_2(alpha) of the homogeneous cooling state in d = 3, from the N = 2
closed form (theory.md#eq-a2, the linear scheme) beside the nonlinear N = 2 and the heated state (theory.md#eq-a2h).

    python examples/fig1.py            # prints the numbers; draws fig1.svg if matplotlib is there
"""

import numpy as np

import sonine

alpha = np.arange(101) / 100
linear = sonine.solve(dim=3, state="hcs", scheme="linear", order=2, alpha=alpha)
nonlinear = sonine.solve(dim=3, state="hcs", scheme="nonlinear", order=2, alpha=alpha)
heated = sonine.solve(dim=3, state="heated", scheme="linear", order=2, alpha=alpha)

for a, l, n, h in zip(alpha[::10], linear.a[::10, 0], nonlinear.a[::10, 0], heated.a[::10, 0]):
    print(f"alpha = {a:.1f}  HCS a_2 linear {l:+.5f}  nonlinear {n:+.5f}  heated {h:+.5f}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(alpha, linear.a[:, 0], label="HCS, the paper's closed form (linear, N = 2)")
    ax.plot(alpha, nonlinear.a[:, 0], "--", label="HCS, nonlinear N = 2")
    ax.plot(alpha, heated.a[:, 0], label="heated, the paper's closed form (linear, N = 2)")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$a_2$")
    ax.legend()
    fig.tight_layout()
    fig.savefig("fig1.svg")
    print("wrote fig1.svg")
