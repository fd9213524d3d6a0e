import numpy as np


def test_pendulum_model_is_the_papers_equation(pendulum):
    """The URDF bar obeys I qdd + m g (l/2) cos q = tau with I = 0.0267, m = 0.5, l = 0.4
    (g the model's |g|)."""
    import pinocchio as pin

    g = pendulum.gravity_magnitude
    model, data = pendulum.model, pendulum.model.createData()
    rng = np.random.default_rng(0)
    for _ in range(10):
        q, v, a = rng.uniform(-3, 3, 3)
        tau = pin.rnea(model, data, np.array([q]), np.array([v]), np.array([a]))[0]
        assert abs(tau - (0.0267 * a + 0.5 * g * 0.2 * np.cos(q))) < 1e-12


def test_true_motion_satisfies_eom_and_matches_paper_values(pendulum, true_motion):
    g = pendulum.gravity_magnitude
    t = np.linspace(0, 1.79, 200)
    s = true_motion.sample(t)
    resid = 0.0267 * s["a"][0] + 0.5 * g * 0.2 * np.cos(s["q"][0]) - s["tau"][0]
    assert np.max(np.abs(resid)) < 1e-10
    # The figures the paper reads off its forward dynamics (sec. 6.2-6.4).
    q, v = true_motion.state(np.array([0.43, 0.76, 1.79]))
    assert np.allclose(q[0], [-2.40, -2.44, -2.40], atol=0.005)
    assert np.allclose(v[0, [0, 2]], [-5.86, 2.85], atol=0.01)
