import pytest

# The tests that read the one shared quick report (tests/report/conftest.py::quick_report) go to one xdist
# worker as one group, and first: the report takes minutes, and started first it runs while the other
# workers take every other test.
SHARED = "quick_report"


def pytest_collection_modifyitems(config, items):
    shared = [i for i in items if SHARED in getattr(i, "fixturenames", ())]
    for item in shared:
        item.add_marker(pytest.mark.xdist_group(SHARED))
    ids = {id(i) for i in shared}
    items[:] = shared + [i for i in items if id(i) not in ids]


@pytest.fixture
def bias_ply():
    from nu_exudyn import load_tyre
    return load_tyre("bias_ply")
