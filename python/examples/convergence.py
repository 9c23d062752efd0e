"""Does the Sonine expansion converge? a_2 of the cooling state (d = 3) at orders 2..12 in the
nonlinear scheme, with the verdict on the sequence, at a weak and a strong inelasticity.

    python examples/convergence.py
"""

import sonine

study = sonine.convergence(dim=3, state="hcs", order=12, alpha=[0.9, 0.3])
for alpha in (0.9, 0.3):
    print(f"alpha = {alpha}")
    for i in range(len(study)):
        if study["scheme"][i] == "nonlinear" and study["alpha"][i] == alpha:
            print(f"  N = {int(study['order'][i]):2d}: a_2 = {study['a2'][i]:+.10f}")
            verdict = (study["verdict"][i], study["best_order"][i], study["a2_estimate"][i])
    print(f"  verdict: {verdict[0]} (best order {verdict[1]:.0f}, a_2 = {verdict[2]:+.10f})")
