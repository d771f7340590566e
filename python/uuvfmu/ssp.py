"""Write the closed-loop SSP: target/fmu/closed_loop.ssp =
   SystemStructure.ssd + resources/uuv_plant.fmu + resources/uuv_controller.fmu   (SSP 1.0)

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
    with docs/ARCHITECTURE.md's Gauss-Seidel protocol.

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
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, cast
from xml.sax.saxutils import quoteattr

from fmpy.model_description import ModelVariable

from . import PathArg, names, scenario

if TYPE_CHECKING:
    from fmpy.ssp.ssd import ParameterSet

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# Outputs declared: the connected ones plus a few recorded by fmpy.ssp (each declared connector
# costs fmpy.ssp one fmi2GetReal per step); inputs declared only when connected.
PLANT_OUTPUTS = ("eta", "eta_dot", "eta_ddot", "nu")
CONTROLLER_OUTPUTS = ("tau", "e", "eta_d")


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


def _component(comp: str, fmu_path: PathArg, source: str, outputs: Iterable[str], inputs: Iterable[str],
               params: Mapping[str, names.Scalar], h: float) -> str:
    vs = names.variables(fmu_path)
    lines = [f'      <ssd:Component name="{comp}" type="application/x-fmu-sharedlibrary" source="{source}">',
             "        <ssd:Connectors>"]
    for base in inputs:
        lines += [_connector(nm, "input") for nm in names.vector_names(fmu_path, base)]
    for base in outputs:
        try:
            vec = names.vector_names(fmu_path, base)
        except KeyError:
            continue
        lines += [_connector(nm, "output") for nm in vec]
    lines.append("        </ssd:Connectors>")
    if params:
        lines += ["        <ssd:ParameterBindings>",
                  "          <ssd:ParameterBinding>",
                  "            <ssd:ParameterValues>",
                  f'              <ssv:ParameterSet version="1.0" name="paper_{comp}">',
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
             h: float = scenario.H) -> str:
    # the SSP's FMUs are FMI 2.0 (wired by scalar element names): expand gave scalars only
    params = cast("dict[str, dict[str, names.Scalar]]",
                  scenario.scenario_params(plant_fmu, controller_fmu, mode=mode))
    wires = names.wiring(plant_fmu, controller_fmu)
    xmlns = " ".join(f'xmlns:{p}="{u}"' for p, u in NS.items())
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssd:SystemStructureDescription {xmlns} name="uuv_closed_loop" version="1.0">',
        '  <ssd:System name="closed_loop" description="uuv_plant + uuv_controller, wired by equal names">',
        "    <ssd:Elements>",
        _component("plant", plant_fmu, "resources/uuv_plant.fmu", PLANT_OUTPUTS, ("tau",), params["plant"], h),
        _component("controller", controller_fmu, "resources/uuv_controller.fmu", CONTROLLER_OUTPUTS,
                   ("eta", "eta_dot", "eta_ddot"), params["controller"], h),
        "    </ssd:Elements>",
        "    <ssd:Connections>",
    ]
    for a, an, b, bn in wires:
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
              t_end: float = scenario.T_END, h: float = scenario.H) -> Path:
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_path.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd_text(plant_fmu, controller_fmu, mode, t_end, h))
        z.write(plant_fmu, "resources/uuv_plant.fmu")
        z.write(controller_fmu, "resources/uuv_controller.fmu")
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
