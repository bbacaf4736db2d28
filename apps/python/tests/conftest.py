import os
import pytest

SOURCE = os.environ.get("QUADSIM_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", "..")))
BINARY = os.environ.get("QUADSIM_BINARY_DIR", os.path.join(SOURCE, "build"))


@pytest.fixture
def scenarios():
    return os.path.join(SOURCE, "apps", "scenarios")


@pytest.fixture
def quadsim_cli():
    return os.path.join(BINARY, "apps", "quadsim")
