"""plantrain.examples: the builders give valid transmissions with the closed forms they state."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import yaml

import plantrain as pt
from plantrain import examples

Z_S, Z_R = Fraction(30), Fraction(72)


@pytest.mark.parametrize(
    ("inp", "out", "held", "ratio"),
    [
        ("s", "c", "r", 1 + Z_R / Z_S),
        ("c", "s", "r", 1 / (1 + Z_R / Z_S)),
        ("r", "c", "s", 1 + Z_S / Z_R),
        ("c", "r", "s", 1 / (1 + Z_S / Z_R)),
        ("s", "r", "c", -Z_R / Z_S),
        ("r", "s", "c", -Z_S / Z_R),
    ],
)
def test_simple_set_gives_the_willis_ratios(inp, out, held, ratio):
    dt = examples.drivetrain(examples.simple_set, inp, out, brakes=[held])
    st = dt.state([f"B_{held}"])
    assert st.kind == "drive" and st.ratio_exact == ratio


def test_simple_set_with_radii_and_own_elements():
    data = examples.simple_set(
        "in",
        "out",
        radii={"sun": 0.02, "planet": 0.015, "ring": 0.05},
        inertias={"in": 2e-3, "out": 5e-3},
        shafts=[
            {"id": "k_in", "between": ["in", "s"], "stiffness": 5.0},
            {"id": "k_out", "between": ["c", "out"], "stiffness": 5.0},
        ],
        clutches=[{"id": "C_rc", "between": ["r", "c"]}, ("s", "r")],
        brakes=[{"id": "B", "body": "r"}],
    )
    dt = pt.Drivetrain.from_dict(data)
    assert set(dt.elements) == {"C_rc", "K_sr", "B"}
    assert {b.id: b.kind for b in dt.bodies}["in"] == "shaft"
    assert "teeth" not in data["planetary_sets"][0]
    assert dt.state(["B"]).ratio == pytest.approx(1 + 0.05 / 0.02, rel=1e-12)


def test_two_inertias_on_a_shaft_ring_at_the_closed_form():
    i1, i2, k = 0.02, 0.05, 1.0e4
    dt = examples.drivetrain(examples.two_inertias, i1, i2, stiffness=k, clutch=False)
    m = dt.state([]).modes()
    assert m.rigid_body_modes == 1
    np.testing.assert_allclose(m.omega, [math.sqrt(k * (1 / i1 + 1 / i2))], rtol=1e-12)
    assert examples.two_inertias()["clutches"] == [{"id": "C", "between": ["a", "b"]}]


def test_grounded_chain_of_two_ring_at_the_closed_form():
    m1, m2, k1, k2 = 0.3, 0.7, 2.0e4, 5.0e3
    dt = examples.drivetrain(examples.chain, [m1, m2], [k1, k2])
    m = dt.state(["BG"]).modes()
    b, c = (k1 + k2) / m1 + k2 / m2, k1 * k2 / (m1 * m2)
    w2 = [(b - math.sqrt(b * b - 4 * c)) / 2, (b + math.sqrt(b * b - 4 * c)) / 2]
    np.testing.assert_allclose(m.omega, np.sqrt(w2), rtol=1e-12)


def test_free_chain_has_one_shaft_fewer_than_bodies():
    data = examples.chain([1.0, 2.0, 3.0], [10.0, 20.0], [0.1, 0.2], grounded=False)
    assert [s["between"] for s in data["shafts"]] == [["A", "B"], ["B", "C"]]
    assert [s["damping"] for s in data["shafts"]] == [0.1, 0.2]
    assert "brakes" not in data and (data["input"], data["output"]) == ("A", "C")


def test_builders_refuse_what_they_cannot_build():
    with pytest.raises(ValueError, match="teeth or radii"):
        examples.simple_set(teeth={"sun": 30, "planet": 21, "ring": 72}, radii={"sun": 0.02})
    with pytest.raises(ValueError, match="need 2 stiffnesses"):
        examples.chain([1.0, 2.0], [10.0])


def test_a_bad_value_is_a_config_error_naming_the_example():
    with pytest.raises(pt.ConfigError) as info:
        examples.drivetrain(examples.two_inertias, -1.0)
    assert str(info.value).startswith("examples.two_inertias")


def test_the_data_round_trips_through_yaml():
    data = examples.simple_set(brakes=["r"], clutches=[("s", "c")])
    text = yaml.safe_dump(data, sort_keys=False)
    assert pt.loads(text).to_dict() == pt.Drivetrain.from_dict(data).to_dict()
