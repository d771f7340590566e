"""Write the closed-loop SSP (SSP 1.0) of the FMI 2.0 FMUs:
   target/fmu/closed_loop.ssp           = SystemStructure.ssd + resources/uuv_plant.fmu
                                          + resources/uuv_controller.fmu
   target/fmu/closed_loop_thrusters.ssp = the same + resources/uuv_thrusters.fmu between them
                                          (controller tau -> thrusters tau_cmd, thrusters tau
                                          -> plant tau)
   target/fmu/closed_loop_tau_applied.ssp = the three-FMU SSP with the tau_applied wiring
                                          (+ thrusters tau_alloc -> controller tau_applied,
                                          controller tau_applied_wired = true)
The connections are uuvfmu.wiring's (one definition for the SSP, the container and libcosim);
the parameter values are the paper scenario's (uuvfmu.scenario), the wiring's own
(uuvfmu.wiring.controller_parameters) and, for the thrusters, the `thruster_params` given
(none: the FMU's defaults).

What the two importers accept (read from their sources, fmpy 0.3.32 / libcosim via libcosimpy 0.0.6):

fmpy.ssp (ssd.py, simulation.py)
  * read_ssd validates SystemStructure.ssd against the SSP 1.0 XSD shipped with fmpy, so the SSD
    must be schema-valid (element order: Connectors, ParameterBindings, Annotations; root:
    System, ..., DefaultExperiment, Annotations).
  * ParameterBindings (embedded ssv:ParameterSet or a resources/*.ssv) are *parsed* but never
    applied: simulate_ssp applies only its `parameter_set` argument, whose parameter names must
    be full paths "<component>.<variable>"; values go through float()/int(), and a Boolean is set
    as `value != 0.0`, so a string "false" would become True: pass Python values (see
    `fmpy_parameter_set`).
  * Every connector of kind "input" is set from its connection each step (unconnected inputs
    would be forced to 0.0), so only connected inputs are declared.  Outputs are recorded.
  * Coupling: Jacobi. Each step every component gets its inputs from the connection values of
    the previous step, steps, then outputs are read; connections are applied after all
    components stepped.  Time is accumulated (time += step_size).  The controller's tau that the
    plant uses in step k was computed from plant outputs of t_{k-1}: one step of delay compared
    with docs/ARCHITECTURE.md's Gauss-Seidel protocol.  From the second step on this is the
    exchange of uuvfmu.master's coupling="jacobi" (and libcosim's), with or without the
    thrusters.  The first step differs: every connector starts at 0.0 and no outputs are read
    before it, so in [0, h] the controller's inputs are 0 (not the plant's initial eta_ddot)
    and the thrusters' command (two FMUs: the plant's tau) is 0 (not the controller's tau of
    t_0).  With a step whose multiples are exact in binary (uuvfmu.cosim.EXACT_STEP) the
    accumulated time is k h exactly, and that first step is the only difference: it decays
    with the loop's transient (tests/python/test_ssp_fmpy.py).

libcosim (ssp_parser.cpp, ssp_loader.cpp)
  * boost::property_tree matches element names literally: the prefixes must be exactly ssd:,
    ssc:, ssv:, osp:.
  * ssd:DefaultExperiment startTime/stopTime, and the step size from an annotation
    <ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm
    baseStepSize=".."/>; optional per component <osp:StepSizeHint value=".."/>.
  * Component-level ParameterBindings only (embedded ssd:ParameterValues/ssv:ParameterSet, or
    source="resources/x.ssv" relative to the .ssd); names are relative to the component; the
    first set is applied as initial values; the variable must be a parameter or input.
  * Connector types ssc:Real/Integer/Boolean/String; connections by component/connector name.
  * Components are kept in an unordered_map: look slaves up by instance name, not by index.
"""
from __future__ import annotations

import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, cast
from xml.sax.saxutils import quoteattr

from fmpy.model_description import ModelVariable

from . import N_AXES, PathArg, names, scenario, wiring
from .fmus import SSP

if TYPE_CHECKING:
    from fmpy.ssp.ssd import ParameterSet

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# The three-FMU SSP's file name (next to SSP, the two-FMU one), and that of the three-FMU SSP
# with the tau_applied wiring.
SSP_THRUSTERS = "closed_loop_thrusters.ssp"
SSP_TAU_APPLIED = "closed_loop_tau_applied.ssp"


def ssp_name(thrusters: bool = False, tau_applied: bool = False) -> str:
    """The default file name of the SSP of this loop: SSP, SSP_THRUSTERS or SSP_TAU_APPLIED
    (ValueError for `tau_applied` without `thrusters`)."""
    wiring.check_tau_applied(thrusters, tau_applied)
    return SSP_TAU_APPLIED if tau_applied else SSP_THRUSTERS if thrusters else SSP


# Outputs declared besides the connected ones, for fmpy.ssp to record (each declared connector
# costs fmpy.ssp one fmi2GetReal per step); inputs are declared only when connected.
# (base name, n): a vector of n elements, n = 0 a scalar variable.
RECORDED: dict[str, tuple[tuple[str, int], ...]] = {
    wiring.PLANT: (("nu", N_AXES),),
    wiring.CONTROLLER: (("e", N_AXES), ("eta_d", N_AXES)),
    wiring.THRUSTERS: (("thrust", 8), ("power", 0), ("alpha", 0)),
}


def _ssv_value(var: ModelVariable, value: names.Scalar) -> str:
    t = "Integer" if var.type == "Enumeration" else var.type
    if t == "Real":
        lit = repr(float(value))
    elif t == "Integer":
        lit = str(int(value))
    elif t == "Boolean":
        lit = "true" if names.coerce(var, value) else "false"
    else:
        lit = str(value)
    return f'<ssv:{t} value={quoteattr(lit)}/>'


def _connector(name: str, kind: str, type_: str = "Real") -> str:
    return f'          <ssd:Connector name={quoteattr(name)} kind="{kind}"><ssc:{type_}/></ssd:Connector>'


def _component(comp: str, fmu_path: PathArg, outputs: Iterable[tuple[str, int]], inputs: Iterable[str],
               params: Mapping[str, names.Scalar], pset_name: str, h: float) -> str:
    vs = names.variables(fmu_path)
    source = f"resources/{names.model_description(fmu_path).coSimulation.modelIdentifier}.fmu"
    lines = [f'      <ssd:Component name="{comp}" type="application/x-fmu-sharedlibrary" source="{source}">',
             "        <ssd:Connectors>"]
    for base in inputs:
        lines += [_connector(nm, "input") for nm in names.vector_names(fmu_path, base)]
    for base, n in outputs:
        lines += [_connector(nm, "output") for nm in wiring.element_names(fmu_path, base, n)]
    lines.append("        </ssd:Connectors>")
    if params:
        lines += ["        <ssd:ParameterBindings>",
                  "          <ssd:ParameterBinding>",
                  "            <ssd:ParameterValues>",
                  f'              <ssv:ParameterSet version="1.0" name={quoteattr(pset_name)}>',
                  "                <ssv:Parameters>"]
        for nm, value in params.items():
            lines.append(f"                  <ssv:Parameter name={quoteattr(nm)}>{_ssv_value(vs[nm], value)}</ssv:Parameter>")
        lines += ["                </ssv:Parameters>",
                  "              </ssv:ParameterSet>",
                  "            </ssd:ParameterValues>",
                  "          </ssd:ParameterBinding>",
                  "        </ssd:ParameterBindings>"]
    lines += ["        <ssd:Annotations>",
              '          <ssc:Annotation type="com.opensimulationplatform">',
              f'            <osp:StepSizeHint value="{h!r}"/>',
              "          </ssc:Annotation>",
              "        </ssd:Annotations>",
              "      </ssd:Component>"]
    return "\n".join(lines)


def ssd_text(plant_fmu: PathArg, controller_fmu: PathArg, mode: int = 1, t_end: float = scenario.T_END,
             h: float = scenario.H, thrusters_fmu: PathArg | None = None,
             thruster_params: Mapping[str, scenario.Value] | None = None,
             plant_outputs: Sequence[str] = wiring.MEASUREMENTS, tau_applied: bool = False) -> str:
    """SystemStructure.ssd of the closed loop: plant + controller, or plant + controller +
    thrusters when `thrusters_fmu` is given (FMI 2.0 FMUs), connected as uuvfmu.wiring.links
    (`plant_outputs`: the plant outputs wired to the controller's inputs; `tau_applied`, with
    `thrusters_fmu` only: also thrusters tau_alloc -> controller tau_applied), with the paper
    scenario's parameter values for controller `mode`, the wiring's controller parameters
    (wiring.controller_parameters) and `thruster_params` (names as in the thruster FMU's model
    description; vectors by base name) for the thrusters."""
    wiring.check_tau_applied(thrusters_fmu is not None, tau_applied, "tau_applied", "thrusters_fmu")
    fmus = wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu)
    loop = wiring.links(thrusters=thrusters_fmu is not None, plant_outputs=plant_outputs,
                        tau_applied=tau_applied)
    # the SSP's FMUs are FMI 2.0 (wired by scalar element names): expand gave scalars only
    params = cast("dict[str, dict[str, names.Scalar]]",
                  scenario.scenario_params(plant_fmu, controller_fmu, mode=mode))
    params[wiring.CONTROLLER].update(cast("dict[str, names.Scalar]", scenario.expand(
        controller_fmu, wiring.controller_parameters(tau_applied))))
    pset_names = {comp: f"paper_{comp}" for comp in params}
    if thrusters_fmu is not None:
        params[wiring.THRUSTERS] = cast("dict[str, names.Scalar]",
                                        scenario.expand(thrusters_fmu, dict(thruster_params or {})))
        pset_names[wiring.THRUSTERS] = wiring.THRUSTERS
        name, description = "uuv_closed_loop_thrusters", \
            "uuv_plant + uuv_controller + uuv_thrusters: controller tau -> thrusters tau_cmd, thrusters tau -> plant"
        if tau_applied:
            name += "_tau_applied"
            description += ", thrusters tau_alloc -> controller tau_applied (tau_applied_wired = true)"
    else:
        name, description = "uuv_closed_loop", "uuv_plant + uuv_controller, wired by equal names"
    xmlns = " ".join(f'xmlns:{p}="{u}"' for p, u in NS.items())
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssd:SystemStructureDescription {xmlns} name="{name}" version="1.0">',
        f'  <ssd:System name="closed_loop" description={quoteattr(description)}>',
        "    <ssd:Elements>",
    ]
    for comp, fmu in fmus.items():
        outputs = [(base, N_AXES) for base in wiring.outputs_of(comp, loop)] + list(RECORDED[comp])
        parts.append(_component(comp, fmu, outputs, wiring.inputs_of(comp, loop), params[comp],
                                pset_names[comp], h))
    parts += [
        "    </ssd:Elements>",
        "    <ssd:Connections>",
    ]
    for a, an, b, bn in wiring.scalar_connections(loop, fmus):
        parts.append(f"      <ssd:Connection startElement=\"{a}\" startConnector={quoteattr(an)} "
                     f"endElement=\"{b}\" endConnector={quoteattr(bn)}/>")
    parts += [
        "    </ssd:Connections>",
        "  </ssd:System>",
        f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{float(t_end)!r}">',
        "    <ssd:Annotations>",
        '      <ssc:Annotation type="com.opensimulationplatform">',
        "        <osp:Algorithm>",
        f'          <osp:FixedStepAlgorithm baseStepSize="{h!r}"/>',
        "        </osp:Algorithm>",
        "      </ssc:Annotation>",
        "    </ssd:Annotations>",
        "  </ssd:DefaultExperiment>",
        "</ssd:SystemStructureDescription>",
        "",
    ]
    return "\n".join(parts)


def build_ssp(plant_fmu: PathArg, controller_fmu: PathArg, out_path: PathArg, mode: int = 1,
              t_end: float = scenario.T_END, h: float = scenario.H, thrusters_fmu: PathArg | None = None,
              thruster_params: Mapping[str, scenario.Value] | None = None,
              plant_outputs: Sequence[str] = wiring.MEASUREMENTS, tau_applied: bool = False) -> Path:
    """Write the SSP (SystemStructure.ssd of `ssd_text`, with its arguments, + the FMUs under
    resources/) to `out_path` (written to a temporary file first, then renamed); returns
    `out_path`."""
    out_path = Path(out_path)
    text = ssd_text(plant_fmu, controller_fmu, mode, t_end, h, thrusters_fmu=thrusters_fmu,
                    thruster_params=thruster_params, plant_outputs=plant_outputs, tau_applied=tau_applied)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_path.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", text)
        for fmu in wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu).values():
            z.write(fmu, f"resources/{names.model_description(fmu).coSimulation.modelIdentifier}.fmu")
    tmp.replace(out_path)
    return out_path


def fmpy_parameter_set(ssp_path: PathArg) -> ParameterSet:
    """The SSD's own ParameterBindings as an fmpy ParameterSet with full names and typed values
    (fmpy's simulate_ssp does not apply bindings itself)."""
    from fmpy.ssp.ssd import ParameterSet, Parameter, read_ssd

    ssd = read_ssd(str(ssp_path))
    conv: dict[str, Callable[[str], names.Scalar]] = {
        "Real": float, "Integer": int, "Enumeration": int,
        "Boolean": lambda v: str(v).strip().lower() in ("true", "1")}
    ps = ParameterSet(name="from_ssd", parameters=[])
    for comp in ssd.system.elements:
        for binding in getattr(comp, "parameterBindings", []):
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    value = conv.get(p.type, str)(p.value)
                    ps.parameters.append(Parameter(name=f"{comp.name}.{p.name}", type=p.type, value=value))
    return ps
