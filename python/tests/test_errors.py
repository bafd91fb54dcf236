"""Bad input gives one clear Python exception, never a crash: an unknown keyword (TypeError
with "did you mean"), a value of the wrong type (TypeError), an invalid value (ValueError
naming the field, from the library's SettingsError), an unknown plugin (PluginError), a model
that throws or returns NaN (ModelEvaluationError with the model's message)."""
import numpy as np
import pytest

import swimcont


@pytest.fixture(scope="module")
def model():
    return swimcont.load_model("nlink", links=3, omega=2, A_1=0.5, A_2=0, k_1=0.01, k_2=1)


def test_model_description(model):
    names = [p.name for p in model.parameters]
    assert "omega" in names and "k_1" in names
    omega = next(p for p in model.parameters if p.name == "omega")
    assert omega.value == 2 and omega.doc and omega.lower == 0 and omega.lower_open
    assert model.state_names == ["phi_1", "phi_2"]
    assert model.options["links"] == 3
    assert "V_bar" in model.measure_names and model.is_swimmer and model.has_symmetry
    assert model.parameter_values["k_1"] == 0.01
    # The same model from the option and parameter tables.
    same = swimcont.load_model("nlink", options={"links": 3}, parameters={"omega": 2, "A_1": 0.5, "A_2": 0,
                                                                          "k_1": 0.01, "k_2": 1})
    assert same.parameter_values == model.parameter_values


def test_unknown_parameter_keyword_is_a_type_error_with_did_you_mean():
    with pytest.raises(TypeError, match="did you mean 'omega'") as e:
        swimcont.load_model("nlink", links=3, omgea=1)
    assert isinstance(e.value, swimcont.SettingsError)
    assert e.value.field == "parameters.omgea"


def test_unknown_settings_keyword_is_a_type_error_with_did_you_mean(model):
    with pytest.raises(TypeError, match="'transient_period'.*did you mean 'transient_periods'"):
        swimcont.solve_orbit(model, transient_period=5)
    with pytest.raises(TypeError, match="did you mean 'max_points'"):
        swimcont.continuation(swimcont.solve_orbit(model, transient_periods=2, ntst=10), parameter="omega",
                              range=(1, 3), max_point=3)
    with pytest.raises(TypeError, match="no parameter 'omgea'; did you mean 'omega'"):
        swimcont.continuation(swimcont.solve_orbit(model, transient_periods=2, ntst=10), parameter="omgea",
                              range=(1, 3))
    with pytest.raises(TypeError, match="did you mean 'follow\\['range'\\]'"):
        swimcont.continuation(swimcont.solve_orbit(model, transient_periods=2, ntst=10), parameter="omega",
                              range=(1, 3), follow={"parameter": "k_1", "rnage": (0, 1)})
    with pytest.raises(TypeError, match="integrator.relative_tolerance"):
        swimcont.simulate(model, periods=1, integrator={"relative_tolerence": 1e-8})


def test_wrong_type_is_a_type_error_naming_the_keyword(model):
    with pytest.raises(TypeError, match="keyword 'ntst'"):
        swimcont.solve_orbit(model, ntst="fifty")
    with pytest.raises(TypeError, match="option 'links'"):
        swimcont.load_model("nlink", links=3.5)


def test_invalid_value_is_a_value_error_naming_the_field(model):
    with pytest.raises(ValueError, match="ntst") as e:
        swimcont.solve_orbit(model, ntst=0)
    assert e.value.field == "ntst"
    start = swimcont.solve_orbit(model, transient_periods=2, ntst=10)
    with pytest.raises(ValueError) as e:
        swimcont.continuation(start, parameter="omega", range=(3, 1))
    assert e.value.field == "lower"
    with pytest.raises(ValueError) as e:
        swimcont.simulate(model, periods=0)
    assert e.value.field == "periods"
    with pytest.raises(ValueError, match="k_1"):
        swimcont.load_model("nlink", links=3, k_1=-1)
    with pytest.raises(ValueError, match="links"):
        swimcont.load_model("nlink", links=1000)


def test_orbit_times_outside_the_period_are_refused(model):
    orbit = swimcont.solve_orbit(model, transient_periods=2, ntst=10).orbit
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        orbit.sample([0.5, 1.5])
    t, z = orbit.sample(11)
    assert z.shape == (11, 2) and t[-1] == pytest.approx(orbit.period)


def test_unknown_plugin_is_a_plugin_error_with_did_you_mean():
    with pytest.raises(swimcont.PluginError, match="did you mean 'nlink'"):
        swimcont.load_model("nlnik")
    with pytest.raises(ValueError, match="name a plugin, not a path"):
        swimcont.load_model("../nlink")


def test_a_model_that_throws_raises_with_its_message():
    model = swimcont.load_model("failing_oscillator", fail_above=1.5, omega=2)
    with pytest.raises(swimcont.ModelEvaluationError, match="cannot be evaluated here"):
        swimcont.simulate(model, periods=2)
    with pytest.raises(swimcont.ModelEvaluationError, match="cannot be evaluated here"):
        swimcont.solve_orbit(model, transient_periods=1, ntst=10)


def test_a_model_that_returns_nan_raises(test_plugin_dir):
    model = swimcont.load_model("nan_oscillator", search_path=[test_plugin_dir])
    names = [p.name for p in model.parameters]
    assert "nan_above" in names
    model = swimcont.load_model("nan_oscillator", search_path=[test_plugin_dir], omega=2, nan_above=1)
    with pytest.raises(swimcont.ModelEvaluationError, match="(?i)nan|not finite|non-finite"):
        swimcont.simulate(model, periods=2)


def test_a_continuation_into_a_failing_region_ends_its_branch_with_the_message():
    model = swimcont.load_model("failing_oscillator", fail_above=1.5, omega=1)
    start = swimcont.solve_orbit(model, transient_periods=5, ntst=20)
    d = swimcont.continuation(start, parameter="omega", range=(0.5, 3), direction="up", max_points=200)
    b = d.branches[0]
    assert b.stop is not swimcont.StopReason.range_end
    assert not b.stop.is_regular_end
    assert b.parameter.max() <= 1.5
    assert not d.complete


def test_to_dataframe_or_a_clear_import_error(model, diagram4, monkeypatch):
    sim = swimcont.simulate(model, periods=2, until_converged=False)
    pytest.importorskip("pandas")
    df = sim.periods.to_dataframe()
    assert list(df["period_index"]) == [1, 2]
    assert np.array_equal(df["V_bar"].to_numpy(), sim.periods.V_bar)
    branch = diagram4.branches[0]
    df = branch.to_dataframe()
    assert len(df) == len(branch) and np.array_equal(df["omega"].to_numpy(), branch.parameter)
    points = diagram4.special_points.to_dataframe()
    assert list(points["label"]) == [p.label for p in diagram4.special_points]
    assert set(points["type"]) == {p.type.value for p in diagram4.special_points}
    assert np.array_equal(points["V_bar"].to_numpy(), [p.measures["V_bar"] for p in diagram4.special_points])
    assert len(diagram4.branch_table().to_dataframe()) == sum(len(b) for b in diagram4.branches)
    # Without pandas: an ImportError that says what to install.
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    with pytest.raises(ImportError, match="python3-pandas"):
        sim.periods.to_dataframe()
