"""The consistency checks of a transmission file: what is refused (a ConfigError at the
user's line, with a hint) and what is only warned (the file still validates).

Every case edits ``tests/data/good/minimal.yaml`` (one simple set: sun1 in, carrier1 out,
ring1 braked; radii 0.02 / 0.015 / 0.05 m) and names the line it expects by the text on it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import plantrain as pt
from plantrain.config import presets
from plantrain.config.io import load_yaml
from plantrain.config.loading import loads
from plantrain.config.messages import did_you_mean
from plantrain.config.scenario import parse_scenario
from plantrain.config.schema import Transmission, validate
from plantrain.structure.assembly import assemble
from plantrain.structure.graph import build_graph, edges_of, element_edges

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parents[1]
MINIMAL = (DATA / "good" / "minimal.yaml").read_text(encoding="utf-8")

RADII = "radii: {sun: 0.02, planet: 0.015, ring: 0.05}"
MEMBERS = "members: {sun: sun1, planet: planet1, ring: ring1}"
LAST_BODY = "  - {id: ring1, kind: ring, inertia: 1.2e-2}\n"
BRAKES = "brakes:\n  - {id: B_ring, body: ring1}"
MESHES = (
    "    meshes:\n"
    "      sun_planet: {stiffness: 2.56e8, damping: 820}\n"
    "      ring_planet: {stiffness: 3.87e8, damping: 820}\n"
)


def edit(*pairs: tuple[str, str], text: str = MINIMAL) -> str:
    for old, new in pairs:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


def line_of(text: str, needle: str) -> int:
    """1-based number of the only line containing ``needle``."""
    found = [n for n, s in enumerate(text.splitlines(), 1) if needle in s]
    assert len(found) == 1, (needle, found)
    return found[0]


def refused(text: str) -> pt.errors.Issue:
    """The first issue of the ConfigError the text raises; every issue has a line and hint."""
    with pytest.raises(pt.ConfigError) as info:
        loads(text, "case.yaml")
    for issue in info.value.issues:
        assert issue.file == "case.yaml" and issue.line is not None and issue.column is not None
        assert issue.hint, issue.format()
    return info.value.issues[0]


def warned(text: str) -> pt.errors.Issue:
    """The only warning the text gets (it must load)."""
    t = loads(text, "case.yaml")
    assert len(t.warnings) == 1, [w.format() for w in t.warnings]
    w = t.warnings[0]
    assert w.file == "case.yaml" and w.line is not None and w.hint
    return w


def second_set(
    sid: str,
    sun: str,
    planet: str,
    ring: str,
    *,
    carrier: str = "carrier1",
    planets: int = 3,
    geometry: str = RADII,
) -> str:
    return (
        f"  - id: {sid}\n    carrier: {carrier}\n"
        f"    members: {{sun: {sun}, planet: {planet}, ring: {ring}}}\n"
        f"    planets: {planets}\n    {geometry}\n" + MESHES
    )


SET1_END = "      ring_planet: {stiffness: 3.87e8, damping: 820}\n"
TWO_MORE = LAST_BODY + (
    "  - {id: sun2, kind: sun, inertia: 1.0e-4}\n  - {id: ring2, kind: ring, inertia: 1.2e-2}\n"
)


def with_second_set(**kw) -> str:
    """Minimal plus a set2 of sun2, planet1 (shared), ring2 on carrier1."""
    return edit(
        (LAST_BODY, TWO_MORE),
        (SET1_END, SET1_END + second_set("set2", "sun2", "planet1", "ring2", **kw)),
    )


# ------------------------------------------------------------------ rule 1: planet counts


def test_planet_shared_with_two_counts_is_refused():
    text = with_second_set(planets=4)
    first = refused(text)
    assert first.path == ("planetary_sets", 1, "planets")
    assert first.line == line_of(text, "planets: 4")
    assert first.message == "planet 'planet1' is 4 planets in set 'set2' but 3 in set 'set1'"
    assert f"at line {line_of(text, 'planets: 3')}" in first.hint


def test_planet_shared_with_one_count_loads_and_graphs_in_both_models():
    t = loads(with_second_set())
    assert t.warnings == []
    g = build_graph(t, planets="individual")
    assert [n for n in g.nodes if n.startswith("planet1")] == [f"planet1.{k}" for k in (1, 2, 3)]
    # four meshes of three planets each: sun and ring of both sets
    assert len([k for _, _, k in g.edges(keys=True) if k[0] == "mesh"]) == 12


# -------------------------------------------------------------- rule 2: the same thing twice


def test_set_written_twice_is_refused():
    text = edit((SET1_END, SET1_END + second_set("set1_again", "sun1", "planet1", "ring1")))
    first = refused(text)
    assert first.path == ("planetary_sets", 1, "members")
    assert first.message == "set 'set1_again' repeats set 'set1': the same carrier and members"
    assert "count twice" in first.hint
    assert f"line {MINIMAL.splitlines().index('    ' + MEMBERS) + 1}" in first.hint


PAIRS = (
    "\ngear_pairs:\n"
    "  - {id: p1, gears: [ga, gb], radii: {ga: 0.02, gb: 0.04}, mesh: {stiffness: 1.0e8}}\n"
    "  - {id: p2, gears: [gb, ga], radii: {ga: 0.02, gb: 0.04}, mesh: {stiffness: 1.0e8}}\n"
    "links:\n  - {id: L, between: [ga, carrier1]}\n"
)
PAIR_BODIES = LAST_BODY + (
    "  - {id: ga, kind: other, inertia: 1.0e-4}\n  - {id: gb, kind: other, inertia: 1.0e-4}\n"
)


def test_gear_pair_written_twice_is_refused_in_either_order():
    text = edit((LAST_BODY, PAIR_BODIES)) + PAIRS
    first = refused(text)
    assert first.path == ("gear_pairs", 1, "gears")
    assert first.line == line_of(text, "id: p2")
    assert first.message == "gear pair 'p2' repeats 'p1': the same gears"


def test_one_gear_pair_is_fine():
    text = edit((LAST_BODY, PAIR_BODIES)) + PAIRS.replace(PAIRS.splitlines()[3] + "\n", "")
    assert loads(text).warnings == []


def test_mesh_shared_by_two_sets_is_warned():
    # sun1 and planet1 in two sets, each with its own ring: the sun mesh is there twice
    text = edit(
        (LAST_BODY, LAST_BODY + "  - {id: ring2, kind: ring, inertia: 1.2e-2}\n"),
        (SET1_END, SET1_END + second_set("set2", "sun1", "planet1", "ring2")),
    )
    w = warned(text)
    assert w.message == (
        "mesh 'set2.sun_planet' joins 'planet1' and 'sun1' as 'set1.sun_planet' does: "
        "its stiffness counts twice"
    )
    assert w.path == ("planetary_sets", 1, "members", "planet")


# ------------------------------------------------------- rule 3: one planet, one axis distance


@pytest.mark.parametrize(
    ("geometry", "outcome"),
    [
        (RADII, "ok"),  # the same gear in both sets: a wide planet
        ("radii: {sun: 0.025, planet: 0.010, ring: 0.045}", "ok"),  # stepped, same axis
        ("radii: {sun: 0.0206, planet: 0.015, ring: 0.0506}", "ok"),  # +1.7 %
        ("radii: {sun: 0.022, planet: 0.014, ring: 0.05}", "warn"),  # +2.9 %
        ("radii: {sun: 0.0232, planet: 0.0135, ring: 0.0502}", "warn"),  # +4.9 %
        ("radii: {sun: 0.0233, planet: 0.0135, ring: 0.0503}", "refuse"),  # +5.1 %
        ("radii: {sun: 0.03, planet: 0.02, ring: 0.07}", "refuse"),  # +42.9 %
    ],
)
def test_shared_planet_must_keep_its_distance_from_the_axis(geometry, outcome):
    text = with_second_set(geometry=geometry)
    if outcome == "ok":
        assert loads(text).warnings == []
        return
    issue = refused(text) if outcome == "refuse" else warned(text)
    assert issue.path == ("planetary_sets", 1, "radii", "planet")
    assert issue.line == line_of(text, geometry)
    assert issue.message.startswith("planet 'planet1' sits at sun + planet = ")
    assert "but sun + planet = 0.02 + 0.015 = 0.035 m in set 'set1'" in issue.message
    assert "stepped planet" in issue.hint


def test_shared_planet_with_another_module_is_refused_with_both_distances():
    teeth = "teeth: {sun: 30, planet: 21, ring: 72}\n    module: 0.002"
    text = edit(
        (LAST_BODY, TWO_MORE),
        (RADII, teeth),
        (
            SET1_END,
            SET1_END
            + second_set(
                "set2", "sun2", "planet1", "ring2", geometry=teeth.replace("0.002", "0.0025")
            ),
        ),
    )
    first = refused(text)
    assert first.path == ("planetary_sets", 1, "teeth", "planet")
    assert first.message == (
        "planet 'planet1' sits at module·(sun + planet)/2 = 0.0025·(30 + 21)/2 = 0.06375 m in "
        "set 'set2' but module·(sun + planet)/2 = 0.002·(30 + 21)/2 = 0.051 m in set 'set1' "
        "(+25.0 %)"
    )


def test_shared_planet_radii_against_teeth_compares_pitch_radii():
    # set1: base radii 0.02 + 0.015 → pitch (0.035)/cos 20° = 0.037246 m;
    # set2: module 1 mm, 45 + 30 teeth → 0.0375 m: +0.7 %, fine
    teeth = "teeth: {sun: 45, planet: 30, ring: 105}\n    module: 0.001"
    assert loads(with_second_set(geometry=teeth)).warnings == []
    # 50 + 30 teeth → 0.040 m: +7.4 %, refused, both sides as pitch radii
    first = refused(with_second_set(geometry=teeth.replace("45", "50").replace("105", "110")))
    assert "(sun + planet)/cos 20° = (0.02 + 0.015)/cos 20° = 0.03725 m in set 'set1'" in (
        first.message
    )


def test_teeth_without_module_are_not_compared_across_sets():
    # no module: the arms are not known in metres; the only warnings are the missing modules
    text = edit((LAST_BODY, TWO_MORE), (RADII, "teeth: {sun: 30, planet: 21, ring: 72}"))
    text = edit(
        (
            SET1_END,
            SET1_END
            + second_set(
                "set2",
                "sun2",
                "planet1",
                "ring2",
                geometry="teeth: {sun: 40, planet: 16, ring: 72}",
            ),
        ),
        text=text,
    )
    t = loads(text)
    assert [w.path for w in t.warnings] == [
        ("planetary_sets", 0, "teeth"),
        ("planetary_sets", 1, "teeth"),
    ]


# -------------------------------------------------------------- rule 4: counts are integers


TEETH_LINE = "teeth: {sun: 30, planet: 21, ring: 72}\n    module: 0.002"


@pytest.mark.parametrize(
    ("value", "hint"),
    [
        ("true", "`true` is a yes/no value, not a count"),
        ('"30"', "write 30 without quotes: quoted, it is a text"),
        ("30.0", "write 30, without the decimal point"),
        ("30.5", "a count has no fraction"),
        ("[30]", "found a list"),
    ],
)
def test_teeth_must_be_plain_integers(value, hint):
    text = edit((RADII, TEETH_LINE.replace("sun: 30", f"sun: {value}")))
    first = refused(text)
    assert first.path == ("planetary_sets", 0, "teeth", "sun")
    assert first.message == "give a whole number of teeth, e.g. 30"
    assert first.hint == hint
    assert first.column == text.splitlines()[first.line - 1].index(value) + 1


@pytest.mark.parametrize("value", ["3.0", "true", '"3"'])
def test_planet_count_must_be_a_plain_integer(value):
    first = refused(edit(("planets: 3", f"planets: {value}")))
    assert first.path == ("planetary_sets", 0, "planets")
    assert first.message == "give a whole number of planets, e.g. 3"


@pytest.mark.parametrize("value", ["true", '"1.0e-4"'])
def test_numbers_are_not_booleans_or_texts(value):
    first = refused(edit(("inertia: 1.0e-4", f"inertia: {value}")))
    assert first.path == ("bodies", 0, "inertia")
    assert "yes/no" in first.hint or "without quotes" in first.hint


def test_integers_are_fine_numbers():
    t = loads(edit(("inertia: 1.2e-2", "inertia: 1")))
    assert t.bodies[3].inertia == 1.0


# ------------------------------------------------------- rule 5: sizes and tooth-count range


@pytest.mark.parametrize(
    ("teeth", "role", "bigger"),
    [
        ("{sun: 72, planet: 21, ring: 30}", "ring", "sun"),
        ("{sun: 20, planet: 40, ring: 40}", "ring", "planet"),
    ],
)
def test_ring_must_be_the_largest_gear(teeth, role, bigger):
    text = edit((RADII, f"teeth: {teeth}\n    module: 0.002"))
    first = refused(text)
    assert first.path == ("planetary_sets", 0, "teeth", "ring")
    assert first.message.startswith("the ring (")
    assert f"no larger than the {bigger}" in first.message


def test_ring_radius_smaller_than_sun_is_refused():
    first = refused(edit((RADII, "radii: {sun: 0.05, planet: 0.015, ring: 0.02}")))
    assert first.message == "the ring (radius 0.02 m) is no larger than the sun (radius 0.05 m)"


def test_double_pinion_ring_must_exceed_its_outer_planet():
    text = edit(
        (MEMBERS, "members: {sun: sun1, planet_inner: planet1, planet_outer: po, ring: ring1}"),
        ("  - id: set1\n", "  - id: set1\n    type: double-pinion\n"),
        (RADII, "radii: {sun: 0.02, planet_inner: 0.01, planet_outer: 0.06, ring: 0.05}"),
        (MESHES, ""),
        ("planetary_sets:\n", "mesh_defaults: {stiffness: 3.0e8}\n\nplanetary_sets:\n"),
        (LAST_BODY, LAST_BODY + "  - {id: po, kind: planet, inertia: 2.0e-5}\n"),
    )
    first = refused(text)
    assert "no larger than the planet_outer" in first.message


def test_internal_gear_pair_ring_must_be_larger():
    bodies = LAST_BODY + (
        "  - {id: pa, kind: other, inertia: 1.0e-4}\n  - {id: rb, kind: ring, inertia: 1.0e-4}\n"
    )
    pair = (
        "\ngear_pairs:\n  - {id: p, type: internal, gears: [pa, rb], radii: {pa: 0.02, rb: R},"
        " mesh: {stiffness: 1.0e8}}\nlinks:\n  - {id: L, between: [pa, carrier1]}\n"
    )
    first = refused(edit((LAST_BODY, bodies)) + pair.replace("R", "0.01"))
    assert first.path == ("gear_pairs", 0, "radii", "rb")
    assert "the internal gear 'rb' (radius 0.01 m) is no larger than 'pa'" in first.message
    assert loads(edit((LAST_BODY, bodies)) + pair.replace("R", "0.06")).warnings == []


@pytest.mark.parametrize(
    ("sun", "ring", "ok"),
    [(5, 47, True), (4, 46, False), (0, 42, False), (-30, 12, False), (30, 1000, True)],
)
def test_tooth_counts_from_5_to_1000(sun, ring, ok):
    planet = (ring - sun) // 2
    text = edit(
        (RADII, f"teeth: {{sun: {sun}, planet: {planet}, ring: {ring}}}\n    module: 0.002")
    )
    if ok:
        loads(text)  # ring fit may warn for the odd sizes; it loads
        return
    first = refused(text)
    assert first.path == ("planetary_sets", 0, "teeth", "sun")
    assert first.message == f"{sun} teeth for 'sun' is no gear"
    assert "5 to 1000" in first.hint


def test_more_than_1000_teeth_are_refused():
    first = refused(edit((RADII, "teeth: {sun: 30, planet: 21, ring: 1001}\n    module: 0.002")))
    assert first.message == "1001 teeth for 'ring' is no gear"


# ---------------------------------------------------- rule 6: planets only in planet roles


def test_planet_in_no_set_is_found_with_its_line():
    text = edit((LAST_BODY, LAST_BODY + "  - {id: planet2, kind: planet, inertia: 2.0e-5}\n"))
    first = refused(text)
    assert first.path == ("bodies", 4, "kind")
    assert first.line == line_of(text, "planet2")
    assert first.message == "planet 'planet2' is in no planetary set"


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (BRAKES, BRAKES + "\n  - {id: B_p, body: planet1}", "cannot be held by a brake"),
        ("output: carrier1", "output: planet1", "cannot be the output"),
        ("input: sun1", "input: planet1", "cannot be the input"),
        (BRAKES, "links:\n  - {id: L, between: [planet1, ring1]}\n" + BRAKES, "a link"),
        (
            BRAKES,
            "shafts:\n  - {id: k, between: [ground, planet1], stiffness: 1.0}\n" + BRAKES,
            "a shaft",
        ),
        (BRAKES, "clutches:\n  - {id: C, between: [sun1, planet1]}\n" + BRAKES, "a clutch"),
    ],
)
def test_a_planet_is_reached_only_by_its_meshes(old, new, message):
    # with individual planets these crashed the graph stage (planet1 is planet1.1 … .3 there)
    first = refused(edit((old, new)))
    assert first.message.startswith("planet 'planet1' ")
    assert message in first.message
    assert "orbits with its carrier" in first.hint


def test_a_planet_cannot_be_another_sets_carrier():
    text = edit(
        (LAST_BODY, TWO_MORE + "  - {id: planet2, kind: planet, inertia: 2.0e-5}\n"),
        (SET1_END, SET1_END + second_set("set2", "sun2", "planet2", "ring2", carrier="planet1")),
    )
    first = refused(text)
    assert first.path == ("planetary_sets", 1, "carrier")
    assert first.message == "planet 'planet1' cannot be the carrier of set 'set2'"


def test_graph_stage_locates_a_loose_planet_of_an_unchecked_transmission():
    """A Transmission built without parse_transmission skips check(); the graph still
    refuses a loose planet with a ConfigError, at the line when the source map is kept."""
    text = edit((LAST_BODY, LAST_BODY + "  - {id: planet2, kind: planet, inertia: 2.0e-5}\n"))
    data, smap = load_yaml(text, "raw.yaml")
    t = Transmission.model_validate(data)
    with pytest.raises(pt.ConfigError) as info:
        build_graph(t)
    assert info.value.issues[0].line is None
    t._smap = smap
    with pytest.raises(pt.ConfigError) as info:
        build_graph(t)
    issue = info.value.issues[0]
    assert (issue.file, issue.line, issue.path) == (
        "raw.yaml",
        line_of(text, "planet2"),
        ("bodies", 4, "kind"),
    )


def test_parsed_transmission_keeps_its_source_map():
    t = loads(MINIMAL, "m.yaml")
    assert t._smap is not None and t._smap.file == "m.yaml"
    assert t._smap.locate(("output",)) == (line_of(MINIMAL, "output:"), 9)


# ------------------------------------------------------------------- warnings


def test_brake_on_input_and_output_are_warned():
    text = edit((BRAKES, BRAKES + "\n  - {id: B_in, body: sun1}\n  - {id: P, body: carrier1}"))
    t = loads(text)
    assert [w.message for w in t.warnings] == [
        "brake 'B_in' holds the input 'sun1'",
        "brake 'P' holds the output 'carrier1'",
    ]
    assert "parking lock" in t.warnings[1].hint
    assert t.warnings[0].line == line_of(text, "B_in")


def test_brake_through_a_link_on_the_input_is_warned():
    text = edit(
        (LAST_BODY, LAST_BODY + "  - {id: shaft_in, kind: shaft, inertia: 1.0e-4}\n"),
        (
            BRAKES,
            "links:\n  - {id: L, between: [shaft_in, sun1]}\n"
            + BRAKES
            + "\n  - {id: B_s, body: shaft_in}",
        ),
    )
    assert (
        warned(text).message == "brake 'B_s' holds the input 'sun1' (through links to 'shaft_in')"
    )


def test_input_linked_to_ground_is_warned_at_the_link():
    text = edit(
        (LAST_BODY, LAST_BODY + "  - {id: x, kind: shaft, inertia: 1.0e-4}\n"),
        (
            BRAKES,
            "links:\n  - {id: L1, between: [sun1, x]}\n  - {id: L2, between: [ground, x]}\n"
            + BRAKES,
        ),
    )
    w = warned(text)
    assert w.message == "the input 'sun1' is linked to ground: it can never turn"
    assert w.path == ("links", 1, "between")


def test_shaft_to_ground_on_input_and_output_is_not_warned():
    # the way a fixed load is modelled (configs/paper_section3d.yaml)
    shafts = "shafts:\n  - {id: k1, between: [sun1, ground], stiffness: 1.0e8}\n"
    shafts += "  - {id: k2, between: [carrier1, ground], stiffness: 1.0e8}\n"
    assert loads(edit((BRAKES, shafts + BRAKES))).warnings == []


@pytest.mark.parametrize(
    ("elements", "message"),
    [
        (
            "brakes:\n  - {id: B1, body: ring1}\n  - {id: B2, body: ring1}",
            "brake 'B2' holds 'ring1' as 'B1' does",
        ),
        (
            "clutches:\n  - {id: C1, between: [sun1, ring1]}\n  - {id: C2, between: [ring1, sun1]}\n"
            + BRAKES,
            "clutch 'C2' joins 'ring1' and 'sun1' as 'C1' does",
        ),
    ],
)
def test_two_elements_on_the_same_bodies_are_warned(elements, message):
    assert warned(edit((BRAKES, elements))).message == message


def test_many_elements_on_one_pair_give_one_warning():
    clutches = "clutches:\n" + "".join(
        f"  - {{id: C{k}, between: [sun1, ring1]}}\n" for k in range(20)
    )
    w = warned(edit((BRAKES, clutches + BRAKES)))
    assert (
        w.message
        == "clutch 'C1' joins 'sun1' and 'ring1' as 'C0' does; so do 18 more ('C2', 'C3', 'C4', …)"
    )


def test_element_joining_linked_bodies_never_changes_anything():
    text = edit(
        (
            BRAKES,
            "links:\n  - {id: L, between: [sun1, carrier1]}\nclutches:\n  - {id: C, between: [carrier1, sun1]}\n"
            + BRAKES,
        )
    )
    assert "it never changes anything" in warned(text).message


def test_body_in_nothing_is_warned():
    text = edit((LAST_BODY, LAST_BODY + "  - {id: spare, kind: other, inertia: 1.0e-3}\n"))
    w = warned(text)
    assert w.message == "body 'spare' is in no mesh, shaft, link or element: nothing connects it"
    assert w.path == ("bodies", 4, "id")


def test_kind_against_role():
    text = edit(("{id: ring1, kind: ring", "{id: ring1, kind: sun"))
    w = warned(text)
    assert w.message == "'ring1' is a sun but is used as ring"
    assert w.path == ("planetary_sets", 0, "members", "ring")
    # kinds shaft and other fit any role
    assert loads(edit(("{id: ring1, kind: ring", "{id: ring1, kind: other"))).warnings == []


def test_ring_that_is_the_next_sets_sun_is_not_warned():
    # documented: a body may be the ring of one set and the sun of the next
    text = edit(
        (
            LAST_BODY,
            LAST_BODY + "  - {id: p2, kind: planet, inertia: 2.0e-5}\n"
            "  - {id: c2, kind: carrier, inertia: 3.0e-3}\n  - {id: r2, kind: ring, inertia: 2.0e-2}\n",
        ),
        (
            SET1_END,
            SET1_END
            + second_set(
                "set2",
                "ring1",
                "p2",
                "r2",
                carrier="c2",
                geometry="radii: {sun: 0.05, planet: 0.02, ring: 0.09}",
            ),
        ),
        (BRAKES, BRAKES + "\n  - {id: B_r2, body: r2}"),
    )
    assert loads(text).warnings == []


@pytest.mark.parametrize(
    ("backlash", "warns"),
    [(1.5e-4, False), (1.0e-4, False), (1.51e-4, True), (0.025, True)],
)
def test_backlash_above_1_percent_of_the_smaller_base_radius(backlash, warns):
    # smaller base radius of the ring-planet mesh: the planet's 0.015 m; 1 % = 150 µm
    text = edit(
        (
            "ring_planet: {stiffness: 3.87e8, damping: 820}",
            f"ring_planet: {{stiffness: 3.87e8, damping: 820, backlash: {backlash}}}",
        )
    )
    t = loads(text)
    if not warns:
        assert t.warnings == []
        return
    [w] = t.warnings
    assert w.path == ("planetary_sets", 0, "meshes", "ring_planet", "backlash")
    assert w.message.startswith(f"backlash {backlash:g} m is ")
    assert "of the base radius 0.015 m of 'planet1' (mesh set1.ring_planet)" in w.message


def test_backlash_from_mesh_defaults_is_warned_once_at_mesh_defaults():
    text = edit(
        (MESHES, ""),
        (
            "planetary_sets:\n",
            "mesh_defaults: {stiffness: 3.0e8, backlash: 5.0e-4}\nplanetary_sets:\n",
        ),
    )
    w = warned(text)
    assert w.path == ("mesh_defaults", "backlash")
    assert w.message == (
        "backlash 0.0005 m is 3.33 % of the base radius 0.015 m of 'planet1' (mesh set1.sun_planet)"
    )


def test_teeth_without_module_are_warned():
    w = warned(edit((RADII, "teeth: {sun: 30, planet: 21, ring: 72}")))
    assert w.path == ("planetary_sets", 0, "teeth")
    assert "modal and matrices need `module` to turn tooth counts into radii" in w.message


def test_warnings_wait_for_errors():
    # a file with an error is refused with its errors only; its oddities come once it loads
    text = edit((LAST_BODY, LAST_BODY + "  - {id: spare, kind: other, inertia: -1.0}\n"))
    with pytest.raises(pt.ConfigError) as info:
        loads(text)
    assert [i.path for i in info.value.issues] == [("bodies", 4, "inertia")]


# --------------------------------------------------- shipped files: no false warnings


SHIPPED = sorted(
    p for p in (ROOT / "configs").glob("*.yaml") if "\ntransmission:" not in p.read_text()
)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_transmissions_have_no_warnings(path):
    assert pt.load(path).transmission.warnings == []


@pytest.mark.parametrize("name", sorted(presets.available()))
def test_presets_have_no_warnings(name):
    assert pt.load(name).transmission.warnings == []


def test_good_test_transmission_has_no_warnings():
    assert pt.load(DATA / "good" / "minimal.yaml").transmission.warnings == []


WARN_FILES = sorted(
    p for p in (DATA / "warn").glob("*.yaml") if "\ntransmission:" not in p.read_text()
)


@pytest.mark.parametrize("path", WARN_FILES, ids=lambda p: p.stem)
def test_each_warning_case_has_only_its_warning(path):
    """The warn corpus files are minimal.yaml plus one oddity: nothing else is warned."""
    t = pt.load(path).transmission
    assert len(t.warnings) == 1, [w.format() for w in t.warnings]


# ---------------------------------------------------- pydantic's wording kept from the user


def test_union_of_text_or_list_is_one_issue():
    text = edit(("input: sun1\n", "notes: {a: 1}\ninput: sun1\n"))
    with pytest.raises(pt.ConfigError) as info:
        loads(text)
    [issue] = info.value.issues
    assert (issue.field, issue.message) == ("notes", "write a text or a list of texts")
    assert issue.hint == "found a mapping (`key: value` entries)"
    assert "list[str]" not in str(info.value) and "str" not in issue.field


def test_list_branch_errors_are_kept_without_branch_names():
    text = edit(("input: sun1\n", "notes:\n  - fine\n  - Set 1: 0.0026\n  - 7\ninput: sun1\n"))
    with pytest.raises(pt.ConfigError) as info:
        loads(text)
    assert [(i.field, i.message) for i in info.value.issues] == [
        ("notes[1]", "write a text"),
        ("notes[2]", "write a text"),
    ]
    assert "needs quotes" in info.value.issues[0].hint


def scenario_issues(extra: str) -> list[pt.errors.Issue]:
    data, smap = load_yaml("title: t\ntransmission: ev-mst\nduration: 1\n" + extra, "s.yaml")
    with pytest.raises(pt.ConfigError) as info:
        parse_scenario(data, smap)
    return info.value.issues


def test_torque_without_type_names_the_types():
    [issue] = scenario_issues("torques:\n  - {body: su1, value: 1}\n")
    assert issue.field == "torques[0]"
    assert issue.message == "give `type:` one of constant, step, ramp, sine, table"
    assert "discriminator" not in issue.message


def test_torque_unknown_type_points_at_the_type():
    [issue] = scenario_issues("torques:\n  - {type: stp, body: su1}\n")
    assert issue.field == "torques[0].type"
    assert (
        issue.message == "unknown type 'stp': give `type:` one of constant, step, ramp, sine, table"
    )
    assert issue.hint.startswith("did you mean 'step'?")
    assert (issue.line, issue.column) == (5, 12)


def test_error_inside_a_tagged_branch_has_no_tag_in_its_path():
    [issue] = scenario_issues("torques:\n  - {type: constant, body: su1, value: x}\n")
    assert issue.field == "torques[0].value"


def test_torque_that_is_no_mapping():
    [issue] = scenario_issues("torques:\n  - junk\n")
    assert issue.message == "write a mapping with `type:` one of constant, step, ramp, sine, table"


def test_long_values_are_not_echoed():
    long = "x" * 10_000
    [issue] = scenario_issues(f"torques:\n  - {{type: {long}, body: su1}}\n")
    assert len(issue.message) < 120 and "…" in issue.message
    first = refused(edit(("ring: ring1}", f"ring: r{long}}}")))
    assert len(first.message) < 80 and first.message.endswith("…'")


def test_bad_id_is_said_plainly():
    first = refused(edit(("id: B_ring", "id: 1B")))
    assert first.message == "'1B' is not a valid id"
    assert first.path == ("brakes", 0, "id")


def test_bad_mapping_key_points_at_the_key():
    [issue] = scenario_issues("elements:\n  1bad: {model: ideal}\n")
    assert (issue.field, issue.line, issue.column) == ("elements.1bad", 5, 3)


# ---------------------------------------------------------------- data built in code


def minimal_data() -> dict:
    """The minimal transmission as the plain mapping a program would build."""
    data, _ = load_yaml(MINIMAL)
    return data


def test_a_dict_gets_the_checks_of_a_file():
    t = validate(minimal_data())
    assert t.source == "<dict>" and t.warnings == []
    same = loads(MINIMAL)
    assert t.model_dump() == same.model_dump()
    assert build_graph(t).graph["order"] == build_graph(same).graph["order"]


def test_unknown_body_in_a_dict_is_a_config_error_naming_the_field():
    data = minimal_data()
    data["clutches"] = [{"id": "C1", "between": ["sun1", "rng1"]}]
    with pytest.raises(pt.ConfigError) as info:
        validate(data, "my model")
    [issue] = info.value.issues
    assert issue.path == ("clutches", 0, "between", 1)
    assert issue.field == "clutches[0].between[1]"
    assert (issue.file, issue.line, issue.column) == ("my model", None, None)
    assert issue.message == "unknown body 'rng1'"
    assert issue.hint.startswith("did you mean 'ring1'")
    assert str(info.value).startswith("my model: clutches[0].between[1]: unknown body 'rng1'")


def test_field_types_of_a_dict_are_named_by_path():
    data = minimal_data()
    data["bodies"][1]["inertia"] = -1.0
    with pytest.raises(pt.ConfigError) as info:
        validate(data)
    [issue] = info.value.issues
    assert (issue.path, issue.file, issue.line) == (("bodies", 1, "inertia"), "<dict>", None)
    with pytest.raises(pt.ConfigError) as info:
        validate(["not", "a", "mapping"])
    assert info.value.issues[0].message == "a transmission file is a mapping of fields"


def test_a_cited_place_is_the_field_path_without_a_file():
    data = minimal_data()
    data["bodies"].append({"id": "planet1", "kind": "other", "inertia": 1.0})
    with pytest.raises(pt.ConfigError) as info:
        validate(data)
    issue = info.value.issues[0]
    assert issue.path == ("bodies", 4, "id")
    assert issue.hint.startswith("first used at bodies[1].id (bodies);")


def test_a_transmission_built_unchecked_is_refused_by_the_graph_not_a_key_error():
    """Transmission(...) checks field types only; the graph stage runs the other checks
    (once) instead of failing with KeyError: 'inertia' in the assembly."""
    data = minimal_data()
    data["brakes"] = [{"id": "B_ring", "body": "ring9"}]
    t = Transmission(**data)
    with pytest.raises(pt.ConfigError) as info:
        assemble(build_graph(t))
    assert info.value.issues[0].path == ("brakes", 0, "body")
    assert info.value.issues[0].message == "unknown body 'ring9'"
    fine = Transmission(**minimal_data())
    assert assemble(build_graph(fine)).M.shape == (4, 4)
    assert fine.warnings == []


def test_element_order_and_mesh_ids_are_those_of_the_graph():
    text = edit(
        (BRAKES, "clutches:\n  - {id: C_sr, between: [sun1, ring1]}\n" + BRAKES),
        (LAST_BODY, TWO_MORE),
        (SET1_END, SET1_END + second_set("set2", "sun2", "planet1", "ring2")),
    )
    t = loads(text.replace("between: [sun1, ring1]}", "between: [sun2, ring1]}"))
    assert t.element_ids == ["C_sr", "B_ring"] == [e.id for e in t.elements]
    assert t.mesh_ids == [
        "set1.sun_planet",
        "set1.ring_planet",
        "set2.sun_planet",
        "set2.ring_planet",
    ]
    assert [m.id for m in edges_of(build_graph(t), "mesh")] == t.mesh_ids
    assert [e.id for e in element_edges(build_graph(t))] == t.element_ids
    individual = [m.id for m in edges_of(build_graph(t, planets="individual"), "mesh")]
    assert individual[:3] == ["set1.sun_planet.1", "set1.sun_planet.2", "set1.sun_planet.3"]
    assert len(individual) == 12


def test_one_did_you_mean_hint():
    assert did_you_mean("rng1", ["ring1", "carrier1"]) == "did you mean 'ring1'?"
    assert did_you_mean("x", ["ring1"], otherwise="elements: ring1") == "elements: ring1"
    assert did_you_mean("evmst", ["ev-mst"], "presets: ev-mst") == (
        "did you mean 'ev-mst'? presets: ev-mst"
    )
    assert did_you_mean("x", ["ring1"]) is None
