"""Names are looked up by the FMUs' one naming rule, never guessed: an unknown name is a
KeyError that names it (no name-guessing aliases)."""
import pytest

from uuvfmu import names, scenario


def test_vector_elements_follow_the_one_rule(plant_fmu):
    assert names.vector_names(plant_fmu, "eta") == [f"eta[{i}]" for i in range(1, 6)]


@pytest.mark.parametrize("name", ["omega_ref", "eta_1", "W"])
def test_an_unknown_scalar_is_an_error_naming_it(controller_fmu, name):
    with pytest.raises(KeyError, match=f"no variable '{name}'"):
        names.scalar_name(controller_fmu, name)


def test_an_unknown_vector_is_an_error_naming_it(plant_fmu):
    with pytest.raises(KeyError, match="no vector 'eta_ref'"):
        names.vector_names(plant_fmu, "eta_ref")


def test_expand_refuses_a_parameter_the_fmu_does_not_have(controller_fmu, controller3_fmu):
    with pytest.raises(KeyError, match="omega_ref"):
        scenario.expand(controller_fmu, {"omega_ref": 0.01})
    with pytest.raises(KeyError, match="no array variable 'gain'"):
        scenario.expand(controller3_fmu, {"gain": [1.0] * 5})
    assert scenario.expand(controller_fmu, {"w": 0.02, "mode": 2}) == {"w": 0.02, "mode": 2}
