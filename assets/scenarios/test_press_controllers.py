"""Testing a force controller in your own CI, with forcelab and pytest.

Copy this file beside your scenarios, point SCENARIO at yours, and run

    python3 -m pytest test_press_controllers.py

with forcelab importable (installed by cmake --install, or PYTHONPATH=<build>/python). Each test
runs the scenario headless (about a second of wall time each) and holds the force response to
numbers, with the tolerance said where it is set. Shipped with forcelab and run in its CI.
"""

import pytest

import forcelab

# The default approach-and-press: 0.1 m/s down onto a 1e4 N/m table, then 10 N of force command.
SCENARIO = "default.yaml"
FORCE = 10.0  # N, what the script commands once in contact
NOISE = 0.1  # N, the scenario's sensor noise (sensor.noise)


@pytest.fixture(scope="module")
def integral():
    return forcelab.run(SCENARIO, set={"controller.type": "integral"})


def test_it_presses_with_the_commanded_force(integral):
    z = integral.metrics["z"]
    assert integral.summary["safety_stop"] is None
    assert z["contact_losses"] == 0
    # Integral control ends with no steady error: within 3 standard deviations of the sensor's
    # noise (the controller sees the force through it).
    assert abs(z["steady_error"]) < 3 * NOISE
    # It settles within 2 s of the step (measured here: 1.3-1.5 s over seeds 1-3).
    assert z["settle_time"] is not None and z["settle_time"] < 2.0
    # The touch-down's passive impact (v sqrt(k m) at 0.1 m/s) peaks near 36 N: not much more.
    assert z["peak_force"] < 40.0


def test_the_log_holds_the_force(integral):
    log = integral.log
    hold = log["t"] > 3.0  # the last second
    assert log["contact"][hold].all()
    assert abs(log["TrueForc[2]"][hold].mean() - FORCE) < 3 * NOISE
    assert (log["SHybrid[2]"][hold] == 1).all()  # z force-controlled all along


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_whatever_the_noise_seed(seed):
    z = forcelab.run(SCENARIO, set={"seed": seed}).metrics["z"]
    assert abs(z["steady_error"]) < 3 * NOISE and z["contact_losses"] == 0


def test_an_inaccurate_actuator(integral):
    # The paper's finding: with 15 % less torque than commanded, integral control still ends at
    # the commanded force, proportional control (eq. 1) does not.
    weak = {"actuator.torque_scale": 0.85}
    i = forcelab.run(SCENARIO, set={**weak, "controller.type": "integral"}).metrics["z"]
    p = forcelab.run(SCENARIO, set={**weak, "controller.type": "proportional"}).metrics["z"]
    assert abs(i["steady_error"]) < 3 * NOISE
    assert abs(p["steady_error"]) > 5.0  # eq. 1's error, here 15 N (the gravity wrench's part)
