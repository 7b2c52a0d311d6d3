import pytest


@pytest.fixture
def bias_ply():
    from nu_exudyn import load_tyre
    return load_tyre("bias_ply")
