"""Where a study goes in the report: the part its kind declares (``StudyKind.part``), in the order of the
argument: the models (thesis chs. 3, 4), the non-uniformities on them (ch. 5, with its phase section),
then the cross-study comparisons drawn from those, the validation, and only then the conclusions
computed from all of it; a part no study declares is left out."""
from ..studies.kinds import kind_of

PARTS = [
    ("fixed-axle", "Models: fixed axle (thesis ch. 4)"),
    ("quarter-car", "Models: quarter car (thesis ch. 5)"),
    ("full-vehicle", "Models: full vehicle (thesis chs. 3, 5)"),
    ("kc", "Models: kinematics and compliance (thesis ch. 3)"),
    ("chapter-5", "Non-uniformities on the three vehicle models (thesis ch. 5)"),
    ("phase", "Phase combinations (thesis section 5.5)"),
    ("validation", "Validation manoeuvres (thesis section 3.4, App. B)"),
    ("diagnose", "Diagnosis"),
    ("production", "From the end of the line to the customer (production)"),
    ("conclusions", "The thesis's conclusions checked (sections 5.6, 6.1)"),
    ("further", "Further studies"),
]
TITLES = dict(PARTS)
#: the parts shown before the side-by-side comparisons (which compare the chapter-5 studies)
BEFORE_COMPARISONS = ("fixed-axle", "quarter-car", "full-vehicle", "kc", "chapter-5", "phase")


def part_of(study) -> tuple[str, str]:
    """(part id, title) of a study; an id the report does not know goes to "Further studies"."""
    pid = kind_of(study).part(study)
    return (pid, TITLES[pid]) if pid in TITLES else ("further", TITLES["further"])


def ordered_parts(studies) -> list[tuple[str, str, list]]:
    groups = {}
    for s in studies:
        groups.setdefault(part_of(s), []).append(s)
    order = [p[0] for p in PARTS]
    return [(pid, title, groups[(pid, title)]) for pid, title in sorted(groups, key=lambda k: order.index(k[0]))]
