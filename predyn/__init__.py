"""predyn: predictive dynamics of human motion.

The motion q(t) and the generalized forces tau(t) that cause it are both unknowns of one
optimization problem; the equations of motion are equality constraints; a physical performance
measure is minimized subject to what is known about the task (Xiang et al., Struct. Multidisc.
Optim. 41:465-479, 2010).
"""

__version__ = "0.1.0"
