"""Each FMU alone, as a user would first try it: `fmpy simulate X.fmu` with no options (the
DefaultExperiment 0..100 s, step 0.001 s; inputs at their start values), then the same through
fmpy.simulate_fmu to look at the outputs."""
import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import timed

FMPY = shutil.which("fmpy", path=str(__import__("pathlib").Path(sys.executable).parent)) or "fmpy"


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_fmpy_cli_simulate(which, request):
    fmu = request.getfixturevalue(which)
    with timed(f"fmpy simulate {fmu.name}"):
        p = subprocess.run([FMPY, "simulate", str(fmu)], capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]


@pytest.mark.parametrize("which", ["plant_fmu", "controller_fmu"])
def test_simulate_fmu_outputs_finite(which, request):
    from fmpy import read_model_description, simulate_fmu
    fmu = request.getfixturevalue(which)
    res = simulate_fmu(str(fmu))
    md = read_model_description(str(fmu))
    de = md.defaultExperiment
    assert res["time"][-1] == pytest.approx(float(de.stopTime))
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outs
    for name in outs:
        assert np.all(np.isfinite(res[name])), name
