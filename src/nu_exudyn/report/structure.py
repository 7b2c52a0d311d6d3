"""Where a study goes in the report: the thesis's order of models, then cross-study comparisons.

Matching is on the study's kind and name so that studies added later land in the right part without
touching this file; anything unmatched goes to "Further studies".
"""
PARTS = [
    ("fixed-axle", "Models: fixed axle (thesis ch. 4)", ("fixed_axle", "frf_", "fixed-axle", "ring")),
    ("quarter-car", "Models: quarter car (thesis ch. 5)", ("quarter",)),
    ("full-vehicle", "Models: full vehicle (thesis chs. 3, 5)", ("vehicle", "full")),
    ("kc", "Models: kinematics and compliance (thesis ch. 3)", ("kc", "k&c", "compliance", "kinematic")),
    ("phase", "Phase combinations (thesis section 5.5)", ("phase", "combined", "combination")),
    ("validation", "Validation manoeuvres (thesis section 3.4, App. B)",
     ("manoeuvre", "brak", "steer", "validation", "circle")),
    ("diagnose", "Diagnosis", ("diagnos", "fit")),
    ("conclusions", "The thesis's conclusions checked (sections 5.6, 6.1)", ("conclusion",)),
]
FURTHER = ("further", "Further studies", ())
ORDER = ["conclusions", "phase", "validation", "kc", "diagnose", "quarter-car", "full-vehicle", "fixed-axle"]


def part_of(study) -> tuple[str, str]:
    text = f"{study.kind} {study.name}".lower()
    by_id = {p[0]: p for p in PARTS}
    for pid in ORDER:      # most specific first: "quarter-car-phase" is a phase study
        pid_, title, words = by_id[pid]
        if any(w in text for w in words):
            return pid_, title
    return FURTHER[0], FURTHER[1]


def ordered_parts(studies) -> list[tuple[str, str, list]]:
    groups = {}
    for s in studies:
        groups.setdefault(part_of(s), []).append(s)
    order = [p[0] for p in PARTS] + [FURTHER[0]]
    return [(pid, title, groups[(pid, title)]) for pid, title in sorted(groups, key=lambda k: order.index(k[0]))]
