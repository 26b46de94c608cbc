"""The Drivetrain API: validated construction, immutability, caching that never changes a
result, and each binding checked against a closed form or the function it binds."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
from pydantic import ValidationError

import plantrain as pt
from plantrain import examples
from plantrain.analysis.kinematics import analyse_all, gear_table
from plantrain.config.schema import Transmission
from plantrain.structure import assemble, build_graph, merge, reduce


def simple_set(zs: int = 30, zr: int = 78) -> dict:
    """Sun input, carrier output, a ring brake B1 and a sun-carrier clutch C1."""
    return examples.simple_set(
        "s",
        "c",
        teeth={"sun": zs, "planet": (zr - zs) // 2, "ring": zr},
        clutches=[{"id": "C1", "between": ["s", "c"]}],
        brakes=[{"id": "B1", "body": "r"}],
        set_id="PG",
    )


@pytest.fixture(scope="module")
def ev() -> pt.Drivetrain:
    return pt.load("ev-mst")


def test_from_dict_gives_the_willis_ratio_exactly():
    dt = pt.Drivetrain.from_dict(simple_set(30, 78))
    assert dt.elements == ("C1", "B1")  # clutches, then brakes
    low = dt.state(["B1"])
    assert low.kind == "drive" and low.dof == 1
    assert low.ratio_exact == 1 + Fraction(78, 30)  # ring held: ω_s/ω_c = 1 + Z_r/Z_s
    assert dt.state(["C1"]).ratio_exact == 1  # locked solid
    assert dt.state([]).kind == "neutral"
    assert dt.state(["C1", "B1"]).kind == "tie-up"
    assert [s.engaged for s in dt.states()] == [(), ("C1",), ("B1",), ("B1", "C1")]  # by size


def test_from_dict_refuses_an_unknown_reference_by_its_field_path():
    data = simple_set()
    data["brakes"] = [{"id": "B1", "body": "rr"}]
    with pytest.raises(pt.ConfigError) as info:
        pt.Drivetrain.from_dict(data)
    (issue,) = info.value.issues
    assert issue.field == "brakes[0].body"
    assert "'rr'" in issue.message and "'r'" in (issue.hint or "")


def test_a_transmission_built_in_code_is_checked_before_use():
    """A pydantic model built directly skips nothing once it becomes a Drivetrain."""
    data = simple_set()
    data["clutches"] = [{"id": "C1", "between": ["s", "nowhere"]}]
    t = Transmission.model_validate(data)  # field types only: no cross-references yet
    with pytest.raises(pt.ConfigError) as info:
        pt.Drivetrain(t)
    assert [i.field for i in info.value.issues] == ["clutches[0].between[1]"]


def test_objects_are_frozen_and_their_arrays_read_only(ev):
    st = ev.gear(1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        st.engaged = ("C_cu",)  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        ev.planets = "individual"  # type: ignore[misc]
    for a in (st.M, st.C, st.K, st.T):
        with pytest.raises(ValueError):
            a[0, 0] = 1.0
    with pytest.raises(ValidationError, match="frozen"):
        ev.transmission.title = "x"  # type: ignore[misc]


def test_a_result_does_not_change_when_others_are_computed(ev):
    first = ev.gear(1)
    M, K = first.M.copy(), first.K.copy()
    omega = first.modes().omega.copy()
    for st in ev.states():  # everything else, in another order
        if st.is_drive:
            st.modes()
    assert first is ev.state(reversed(first.engaged))  # cached by its set of elements
    np.testing.assert_array_equal(first.M, M)
    np.testing.assert_array_equal(first.K, K)
    np.testing.assert_array_equal(first.modes().omega, omega)


def test_bindings_equal_the_functions_they_bind(ev):
    t = ev.transmission
    g = build_graph(t)
    table = gear_table(analyse_all(g))
    assert ev.gears() == table
    assert [gear.name for gear in ev.gears().forward] == ["1", "2", "3", "4", "5", "6", "7"]
    engaged = table.forward[2].states[0]
    system = reduce(assemble(g), merge(g, engaged))
    st = ev.state(engaged)
    np.testing.assert_array_equal(st.M, system.M)
    np.testing.assert_array_equal(st.K, system.K)
    np.testing.assert_array_equal(st.T, system.T)
    assert st.coordinates == system.coordinates
    assert ev.gear(3) is st


def test_with_changes_is_a_validated_copy(ev):
    i = ev.full.coordinates.index("su1")
    before = ev.full.inertia[i]
    lighter = ev.with_changes({"su1.inertia": 0.02})
    assert lighter.full.inertia[i] == 0.02
    assert ev.full.inertia[i] == before  # the original is untouched
    assert lighter.with_changes({"bodies.su1.inertia": before}).full.inertia[i] == before
    with pytest.raises(pt.ConfigError) as info:
        ev.with_changes({"su9.inertia": 1.0})
    assert "su1" in (info.value.issues[0].hint or "")
    with pytest.raises(pt.ConfigError) as info:
        ev.with_changes({"su1.inertia": -1.0})
    assert info.value.issues[0].field == "bodies[0].inertia"


def test_with_changes_of_teeth_changes_the_exact_ratio():
    dt = pt.Drivetrain.from_dict(simple_set(30, 78))
    other = dt.with_changes({"PG.teeth.sun": 26, "PG.teeth.planet": 26})
    assert other.state(["B1"]).ratio_exact == 1 + Fraction(78, 26)
    assert dt.state(["B1"]).ratio_exact == 1 + Fraction(78, 30)


def test_state_names_an_unknown_element_with_the_close_ones(ev):
    with pytest.raises(pt.TopologyError, match="C_ru1"):
        ev.state(["C_ru"])
    with pytest.raises(pt.TopologyError, match="gears: 1, 2, 3, 4, 5, 6, 7"):
        ev.gear("R1")


def test_campbell_crossings_are_where_an_order_line_meets_a_frequency(ev):
    cb = ev.campbell(speed=(0, 6000), harmonics=2)
    assert [g.gear for g in cb.gears] == [g.name for g in ev.gears().forward]
    found = 0
    for gear in cb.gears:
        orders = {o.owner: o.order for o in gear.orders}
        for c in gear.crossings:
            # mesh frequency h·order·n/60 [Hz] at input speed n [rpm] equals the natural one
            assert c.harmonic * orders[c.owner] * c.speed_rpm / 60 == pytest.approx(
                c.frequency_hz, rel=1e-12
            )
            assert 0 <= c.speed_rpm <= 6000
            found += 1
    assert found > 0


def test_repr_is_one_line(ev):
    text = repr(ev)
    assert "\n" not in text
    assert "16 bodies" in text and "6 elements" in text and "input su1" in text


def test_the_graph_view_is_frozen(ev):
    g = ev.graph()
    assert g is ev.graph()
    with pytest.raises(nx.NetworkXError, match="Frozen"):
        g.add_node("x")


def test_draw_returns_its_figure_and_draws_into_given_axes(ev):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = ev.draw(["C_ru1", "C_co"])
    assert fig.axes and fig.axes[0].has_data()
    own, ax = plt.subplots()
    assert ev.draw(ax=ax) is own
    assert ax.has_data()
    plt.close("all")


def test_load_takes_the_planet_model():
    lumped, apart = pt.load("ev-mst"), pt.load("ev-mst", planets="individual")
    planets = sum(ps.planets for ps in lumped.sets)
    lumped_planets = len(lumped.sets)  # one planet body per simple set in ev-mst
    assert len(apart.graph()) - len(lumped.graph()) == planets - lumped_planets


@pytest.mark.kernel
def test_a_scenario_runs_alike_twice_and_from_a_given_clutch_state(configs_dir):
    from plantrain.dynamics import simulate as simulate_data

    sc = pt.load_scenario(configs_dir / "paper_section4.yaml")
    assert sc.data.initial_engaged == ["C_ru2"]
    first, again = sc.simulate(t_span=(0.0, 0.3)), sc.simulate(t_span=(0.0, 0.3))
    np.testing.assert_array_equal(first.omega, again.omega)
    low = sc.drivetrain.gear(1)  # C_ru1 instead of the file's C_ru2
    run = pt.simulate(sc, t_span=(0.0, 0.3), initial=low)
    changed = sc.data.model_copy(update={"initial_engaged": ["C_ru1"]})
    expected = simulate_data(changed, sc.drivetrain.transmission, t_span=(0.0, 0.3))
    np.testing.assert_array_equal(run.omega, expected.omega)
    assert not np.array_equal(run.omega, first.omega)
    assert sc.data.initial_engaged == ["C_ru2"]  # the scenario itself is unchanged
