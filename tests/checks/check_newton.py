"""Newton converges quadratically with the exact stiffness: on a strongly
nonlinear step (Case I material at 1.2e-4 strain, near the peak, in one load
step) each residual ratio r_{k+1} ~ r_k^2 once r_k < 1e-1, until round-off
(~1e-10, spec: positions carry u to 1e-16 |X|). We require the convergence
order log r_{k+1} / log r_k >= 1.8 on every such pair; the paper's linearised
angle (Eq. 33) or a missing Hessian term gives order 1 and fails this."""
import math
from common import arguments, run, check, finish

args = arguments()
s = run(args, None, ["Material/Young modulus=50e9", "Potential/Cut-off=1.0114",
                     "Boundary conditions/Prescribed displacement=1.2e-4", "Solver/Linear solver=direct",
                     "Output/Write VTU=false"], "newton")
h = s["last_newton_residual_history"]
print("residual history:", h)
pairs = [(a, b) for a, b in zip(h[1:], h[2:]) if a < 1e-1 and b > 1e-10]
check(len(pairs) >= 2, f"{len(pairs)} iterations in the quadratic range (>= 2 needed)")
for a, b in pairs:
    order = math.log(b) / math.log(a)
    check(order >= 1.8, f"r = {a:.3e} -> {b:.3e}: order {order:.2f}")
check(s["newton_iterations"] <= 6, f"{s['newton_iterations']} Newton iterations (<= 6)")
finish()
