"""The distribution itself at alpha = 0 (d = 3, cooling state), where the Sonine series is
only asymptotic: the tail-adapted basis's f / phi along the speed, its error estimate and
whether it is resolved, far into the tail.

    python examples/distribution.py
"""

import sonine

profile = sonine.distribution(dim=3, state="hcs", order=20, alpha=0, basis="tail",
                              cmax=10, step=1)
print("   c       f / phi           f    error of f   resolved")
for c, r, f, e, ok in zip(profile["c"], profile["f_over_phi"], profile["f"],
                          profile["f_err"], profile["resolved"]):
    print(f"{c:4.0f} {r:13.6e} {f:11.4e} {e:12.2e}   {ok}")
