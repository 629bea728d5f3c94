"""The thesis' own words behind each verdict of ``sil compare`` and of ``sil run``'s report.

Every row that carries a verdict is judged on a claim the thesis makes; ``QUOTES`` holds that
claim as the thesis words it, with its section, so that a reader sees the words beside our
criterion and our figure. A quote is the thesis' text verbatim, cut with " ... " where the text
has a formula or a passage between the parts quoted (tests/sil/test_quotes.py checks each one
against ``../shared/reference/thesis.md`` where that file is present). Keys are
``(row id, metric)`` patterns in ``fnmatch`` syntax; the first match wins.
"""

from __future__ import annotations

from fnmatch import fnmatchcase

# (id pattern, metric pattern, section, the thesis' words)
QUOTES: list[tuple[str, str, str, str]] = [
    ("fig3.4", "*", "3.1, Fig 3.4",
     "the desired speed was reached in approximately 20 seconds with no overshoot"),
    ("fig3.8", "*", "3.2, Fig 3.8",
     "All sets of gains achieved the set depth within 60 seconds of the step input"),
    ("fig3.14", "*", "3.3, Fig 3.14",
     "the derivative term is then seen to remove the overshoot. Selection of the PID controller with these"
     " gains resulted in achieving the desired set point within 20 seconds"),
    ("fig3.15", "*", "3.3, Fig 3.15",
     "the derivative term removes the overshoot resulting in the desired set point being achieved within "
     "20 seconds"),
    ("fig3.16", "*", "3.4, Fig 3.16",
     "the AUV arrives at the new desired depth in less than 1100 seconds moving at a velocity ... of 1.5 "
     "m/s"),
    ("fig3.17", "*", "3.4, Fig 3.17",
     "The top down view of the circular spiral descent can be seen in Figure 3.17 a)"),
    ("fig3.21", "*", "3.5, Fig 3.21",
     "the AUV manages to enter the hit region for each waypoint in every case"),
    ("fig5.10.regen.15", "*", "5.2.3.3, Fig 5.15",
     "both pump in ... and regen air ... engage to increase the water volume to 45L. This combination "
     "results in a reduction in the pressure difference ... across the pump and a lower energy consumption"
     " compared to the Pressure Assist mode"),
    ("fig5.10.regen.*", "*", "5.2.3.3",
     "Since the Regenerative mode has proven to be of equal or better efficiency to the other three modes "
     "it was used for the remainder of this thesis"),
    ("fig5.10.static.40", "failure_s", "5.2.3, Fig 5.10",
     "to the 40 MPa pressure at which point there were no results due to the pump failing to provide flow "
     "at this pressure"),
    ("table5.2.*", "*", "5.2, Table 5.2",
     "the pressure is listed as a percentage of the original ... at the final VBS Tank ① air volumes ... "
     "for both the static and expanded modes"),
    ("fig5.18", "rise_s", "5.3, Fig 5.18",
     "quickly changes from 0 kg to the commanded 20 kg in approximately 60 seconds"),
    ("fig5.18", "fall_s", "5.3, Fig 5.18",
     "Reducing back to 0 kg takes longer (200 seconds)"),
    ("fig5.21", "*", "5.4, Fig 5.21",
     "the inclusion of the derivative gain prevents overshoot as the feedback settles at the set point "
     "near 250 seconds"),
    ("fig5.24", "reach_s", "5.5, Fig 5.24",
     "the pitch was found to achieve the set value within 400 seconds"),
    ("fig5.26", "depth_*", "5.6, Fig 5.26",
     "The depth response, shown as a solid line, can be seen to repeat the results from Figure 5.21 "
     "reaching the desired depth at 430s"),
    ("fig5.26", "pitch_*", "5.6, Fig 5.26",
     "the desired pitch is still achieved albeit in a slightly longer length of time than when operating "
     "independently"),
    ("fig6.1", "reach_s", "6.1, Fig 6.1",
     "the resulting AUV pitch quickly achieves this desired ... pitch in less than 20 seconds"),
    ("fig6.1", "aft_*", "6.1, Fig 6.1",
     "their deflection reaches just over ... and then reduces to a slightly lower steady-state value"),
    ("fig6.1", "vbs_change_kg", "6.1, Fig 6.1",
     "Little VBS reaction is observed from the VBS in Figure 6.1 c)"),
    ("fig6.5", "*", "6.2, Fig 6.5",
     "A gain of ... was ultimately selected as it resulted in the smallest steady state error"),
    ("fig6.6", "reach_s", "6.2, Fig 6.6",
     "the pitch response seen in Figure 6.6 a) quickly achieves its set point"),
    ("fig6.6", "aft_*", "6.2, Fig 6.6",
     "With the new control strategy the aft hydroplane deflection angle slowly reduces toward"),
    ("fig6.6", "mass_shift_kg", "6.2, Fig 6.6",
     "the VBS can be seen to slowly respond by increasing the aft VBS mass and reducing the fore VBS mass"),
    ("fig6.3", "mean_fore_deg", "6.1, Fig 6.3",
     "These fore planes react immediately to the depth error and eventually hold steady at a deflection "
     "angle near"),
    ("fig6.3", "vbs_mass_change_kg", "6.1, Fig 6.3",
     "The small offset observed in the VBS response does not significantly reduce the deflection angles"),
    ("fig6.7", "*", "6.2, Fig 6.7",
     "an increase in the proportional gain showed some improvement on the steady state error; however, the"
     " integral term was necessary to have a significant effect"),
    ("fig6.8", "mean_fore*", "6.2, Fig 6.8",
     "the fore deflection angle reaches a maximum angle of just over ... after which it decreases to "
     "approximately"),
    ("fig6.8", "mean_aft_deg", "6.2, Fig 6.8",
     "the two masses are observed diverging at 300s at which time the aft deflection angle ... begins to "
     "reduce as well"),
    ("fig6.10", "vbs_energy_kJ", "6.2, Fig 6.10",
     "the value in this simulation from continuous filling and emptying gave a result of 339 kJ"),
    ("fig6.11", "*", "6.2, Fig 6.11",
     "The results of the lower frequency passband show a less fluctuating feedback signal for the VBS to "
     "follow"),
    ("fig6.12", "energy_kJ", "6.2, Fig 6.12",
     "The inclusion of the filter corresponds to an overall reduction in power consumed by over 20% with a"
     " result of 264 kJ (from 339 kJ)"),
    ("fig6.16", "fore_*", "6.3.1, Fig 6.16",
     "the fore hydroplane deflection angle ... with the filtered result reducing to approximately"),
    ("fig6.16", "aft_*", "6.3.1, Fig 6.16",
     "the aft hydroplane deflection ... with its filtered result ending around a stable"),
    ("s6.3.1.novbs", "saturation_s", "6.3.1, Fig 6.14",
     "The fore hydroplane deflection ... can be seen in Figure 6.14 c) to repeatedly hit the saturation "
     "limit"),
    ("s6.3.1.novbs", "mean_fore_deg", "6.3.1, Fig 6.14",
     "at steady state, oscillates about an average value of"),
    ("s6.3.1.*", "saturation_s", "6.3.1, Fig 6.15",
     "WITH HYDROPLANE AND VBS RESULTING IN REDUCTION OF MEAN DEFLECTIONS AND ELIMINATION OF SATURATIONS"),
    ("s6.3.1.*", "energy_*", "6.3.1",
     "the energy cost running with VBS was estimated to be 797 kJ which is significant in comparison to "
     "without the VBS which was estimated to be just 273 kJ"),
    ("s6.3.2.novbs", "*", "6.3.2, Fig 6.18",
     "the feedback depth diverges from the set depth over the course of the test"),
    ("s6.3.2.*", "mean_fore_deg", "6.3.2, Fig 6.19",
     "the fore hydroplane does not reach saturation in Figure 6.19 c), which becomes 3° after reaching a "
     "peak of approximately 15°"),
    ("s6.3.2.*", "*", "6.3.2, Fig 6.19",
     "the AUV is now able to achieve the desired depth closely following the set depth over the course of "
     "the test"),
    ("s6.3.3.novbs", "*", "6.3.3, Fig 6.21",
     "a steady depth and pitch until just past 900s when the AUV begins to ascend"),
    ("s6.3.3.*", "energy_kJ", "6.3.3",
     "only 409 kJ is required to operate with the VBS and 431 kJ is required without VBS control"),
    ("s6.3.3.*", "mean_fore_deg", "6.3.3, Fig 6.22",
     "the fore deflection angle ... remains close to ... for the entirety of the test"),
    ("s6.3.3.*", "*", "6.3.3, Fig 6.22",
     "both the AUV depth and pitch are kept stable throughout the entire test"),
    ("s6.3.4.novbs", "*", "6.3.4, Fig 6.24",
     "can be seen to increase until it reaches approximately 5° where it holds for the duration of the "
     "test"),
    ("s6.3.4.*", "*", "6.3.4, Fig 6.25",
     "increasing initially to ... then reducing over time as it reacts to the AUV's downward motion"),
]


def quote(id_: str, metric: str) -> tuple[str, str] | None:
    """(section, the thesis' words) behind row ``id_``/``metric``, or None where the thesis says
    nothing that row could be judged on."""
    for ip, mp, sec, words in QUOTES:
        if fnmatchcase(id_, ip) and fnmatchcase(metric, mp):
            return sec, words
    return None


def verdict(holds: bool | None) -> str:
    """A row's verdict in words: 'holds' only on the thesis' own criterion."""
    return {True: "holds", False: "not reproduced", None: "information"}[holds]


def row(id_: str, metric: str, thesis: float | None, ours: float | None, unit: str, holds: bool | None,
        note: str = "") -> dict:
    """One comparison row: the thesis' figure where it states one, ours, the verdict on the
    criterion in ``note`` and the thesis' words it judges (``quote``: "section: words", or "")."""
    import math

    if isinstance(ours, float) and not math.isfinite(ours):
        ours = None
    q = quote(id_, metric)
    return {"id": id_, "metric": metric, "thesis": thesis, "ours": ours, "unit": unit, "holds": holds,
            "verdict": verdict(holds), "quote": f"{q[0]}: \"{q[1]}\"" if q else "", "note": note}
