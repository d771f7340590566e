"""Write the closed loop as one FMU with fmpy's container FMU (fmpy 0.3.32):
target/fmu/closed_loop_container.fmu (plant + controller) and
target/fmu/closed_loop_thrusters_container.fmu (plant + controller + thrusters: controller tau
-> thrusters tau_cmd, thrusters tau -> plant tau) and
target/fmu/closed_loop_tau_applied_container.fmu (the three FMUs with the tau_applied wiring:
also thrusters tau_alloc -> controller tau_applied, the controller's tau_applied_wired = true).
The connections are uuvfmu.wiring's (one definition for the SSP, the container and libcosim).

fmpy 0.3.32 has no `fmpy.fmucontainer.create_fmu_container` any more: the container is
`fmpy.container_fmu.cli.create_container_fmu(configuration, unzipdir, filename)` with a
`fmpy.container_fmu.config.Configuration(parallelDoStep, modelDescription, components,
connections, variableMappings)`; the runtime is a Rust shared library shipped in
fmpy/container_fmu/binaries/, configured by resources/container.json.

Bug worked around here: fmpy/container_fmu/__init__.py, `write_configuration`, the loop over
`configuration.connections` writes `"variableType": c.startConnectors[0].type`, i.e. the FMI 2
type name "Real" (the loop over the container's own variables just above maps Real->Float64 and
Integer->Int32, the connections loop does not).  The Rust runtime only knows FMI 3 type names
(Float64, Int32, ...), so an FMI 2 Real connection is rejected ("Connections of type .. are not
supported"; in fmpy 0.3.32 instantiation fails with
"Failed to parse configuration file: unknown variant `Real`, expected one of `Float32`,
`Float64`, ...").  We rewrite the connection types
in resources/container.json inside the generated .fmu (`_patch_connection_types`).

Coupling scheme of the runtime (container-fmu, doStep -> doFixedStep): with
parallelDoStep=False (True reaches a `todo!()` in this version: never use it) every component
is stepped in list order from t_k with the inputs it already holds, and only after all of
them stepped are the connections propagated, in the order of the connections list: for each
connection get(src) then set(dst).  exitInitializationMode propagates once before the inner
exitInitializationMode.  Our connection list is plant->controller (eta, eta_dot, eta_ddot)
first and controller->plant (tau) last, so at every t_k the controller's inputs are set before
its tau is read, and the tau the plant holds for [t_k, t_k+h] is the controller's direct
feedthrough of the plant outputs of t_k: the same exchange as the Gauss-Seidel protocol of
docs/ARCHITECTURE.md (plant and controller both step from t_k with inputs of t_k; the order of
the two doStep calls does not matter then). With the thrusters the list is plant->controller,
controller->thrusters (tau_cmd), [thrusters->controller (tau_alloc -> tau_applied),]
thrusters->plant (tau): tau_alloc, a direct feedthrough of tau_cmd, is read after the command
of t_k is set, as the fmpy master reads it.  The container should therefore reproduce the fmpy
master to round-off, provided the inner FMUs answer fmi2GetReal in initialization mode with
their initial outputs.  The container exposes as outputs the plant's eta/nu and the
controller's tau/e/s/eta_d (and the thrusters' outputs of `EXPOSED`, with the tau_applied
wiring also their tau_alloc), the controller `mode` as an Integer parameter (start 1) and, with
the tau_applied wiring, the controller parameters it needs (uuvfmu.wiring.controller_parameters)
with their values as start values.
"""
from __future__ import annotations

import json
import shutil
import tempfile
import uuid
import zipfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import cast

from . import N_AXES, PathArg, names, scenario, wiring
from .fmus import CONTAINER


def _patch_connection_types(fmu_path: Path) -> int:
    """Rewrite FMI 2 type names in container.json's connections; returns how many were fixed."""
    fix = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Int32"}
    with zipfile.ZipFile(fmu_path) as z:
        items = [(i, z.read(i.filename)) for i in z.infolist()]
    fixed = 0
    out = []
    for info, data in items:
        if info.filename.replace("\\", "/") == "resources/container.json":
            cfg = json.loads(data)
            for c in cfg.get("connections", []):
                if c.get("variableType") in fix:
                    c["variableType"] = fix[c["variableType"]]
                    fixed += 1
            for v in cfg.get("variables", []):
                if v.get("variableType") in fix:
                    v["variableType"] = fix[v["variableType"]]
            data = json.dumps(cfg, indent=4).encode()
        out.append((info, data))
    tmp = fmu_path.with_suffix(".fmu.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for info, data in out:
            z.writestr(info.filename, data)
    tmp.replace(fmu_path)
    return fixed


# The three-FMU container's file name (next to fmus.CONTAINER, the two-FMU one), and that of the
# three-FMU container with the tau_applied wiring.
CONTAINER_THRUSTERS = "closed_loop_thrusters_container.fmu"
CONTAINER_TAU_APPLIED = "closed_loop_tau_applied_container.fmu"


def container_name(thrusters: bool = False, tau_applied: bool = False) -> str:
    """The default file name of the container of this loop: CONTAINER (uuvfmu.fmus),
    CONTAINER_THRUSTERS or CONTAINER_TAU_APPLIED (ValueError for `tau_applied` without
    `thrusters`)."""
    wiring.check_tau_applied(thrusters, tau_applied)
    return CONTAINER_TAU_APPLIED if tau_applied else CONTAINER_THRUSTERS if thrusters else CONTAINER

# The outputs the container exposes, per component: (base name, n), n elements base[1]..base[n],
# n = 0 the scalar `base`.
EXPOSED: dict[str, tuple[tuple[str, int], ...]] = {
    wiring.PLANT: (("eta", N_AXES), ("nu", N_AXES)),
    wiring.CONTROLLER: (("tau", N_AXES), ("e", N_AXES), ("s", N_AXES), ("eta_d", N_AXES)),
    wiring.THRUSTERS: (("tau", N_AXES), ("thrust", 8), ("power", 0), ("alpha", 0)),
}
# Exposed besides `EXPOSED` with the tau_applied wiring.
EXPOSED_TAU_APPLIED: dict[str, tuple[tuple[str, int], ...]] = {
    wiring.THRUSTERS: (("tau_alloc", N_AXES),),
}


def build_container(plant_fmu: PathArg, controller_fmu: PathArg, out_path: PathArg, mode: int = 1,
                    t_end: float = scenario.T_END, h: float = scenario.H,
                    thrusters_fmu: PathArg | None = None,
                    thruster_params: Mapping[str, scenario.Value] | None = None,
                    plant_outputs: Sequence[str] = wiring.MEASUREMENTS, tau_applied: bool = False) -> Path:
    """Write the container FMU (FMI 2.0 FMUs inside) to `out_path`; returns it.

    plant + controller, or plant + controller + thrusters when `thrusters_fmu` is given,
    connected as uuvfmu.wiring.links (`plant_outputs`: the plant outputs wired to the
    controller's inputs; `tau_applied`, with `thrusters_fmu` only: also thrusters tau_alloc ->
    controller tau_applied, with the controller parameters of wiring.controller_parameters as
    container parameters controller.<name> and the thrusters' tau_alloc exposed). `mode`: the
    start value of the container parameter controller.mode; `thruster_params` (names of the
    thruster FMU's model description, vectors by base name): container parameters
    thrusters.<element name> with those start values."""
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import (CoSimulation, DefaultExperiment, ModelDescription,
                                        ModelVariable, Unknown)

    wiring.check_tau_applied(thrusters_fmu is not None, tau_applied, "tau_applied", "thrusters_fmu")
    fmus = {name: Path(fmu)
            for name, fmu in wiring.component_fmus(plant_fmu, controller_fmu, thrusters_fmu).items()}
    loop = wiring.links(thrusters=thrusters_fmu is not None, plant_outputs=plant_outputs,
                        tau_applied=tau_applied)
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)

    comp: dict[str, tuple[Component, dict[str, ModelVariable]]] = {}
    for name, fmu in fmus.items():
        md_fmu = read_model_description(str(fmu))
        comp[name] = (Component(name=name, filename=fmu, modelDescription=md_fmu),
                      {v.name: v for v in md_fmu.modelVariables})

    variables = [ModelVariable(type="Real", variability="continuous", causality="independent", name="time")]
    mappings = {}
    outputs = []

    for name, exposed in EXPOSED.items():
        if name not in fmus:
            continue
        c, vs = comp[name]
        if tau_applied:
            exposed = exposed + EXPOSED_TAU_APPLIED.get(name, ())
        for base, n in exposed:
            for nm in wiring.element_names(fmus[name], base, n):
                mv = ModelVariable(type="Real", variability="continuous", causality="output",
                                   initial="calculated", name=f"{name}.{nm}",
                                   description=vs[nm].description)
                variables.append(mv)
                mappings[mv] = [(c, vs[nm])]
                outputs.append(mv)

    def parameter(name: str, nm: str, value: names.Scalar, description: str) -> None:
        c, vs = comp[name]
        v = vs[nm]
        if v.type == "Real":
            start = repr(float(value))
        elif v.type == "Integer":
            start = str(int(value))
        elif v.type == "Boolean":
            start = "true" if names.coerce(v, value) else "false"
        else:
            raise TypeError(f"{fmus[name].name}: parameter '{nm}' is {v.type}; the container "
                            f"exposes Real, Integer and Boolean parameters only")
        pv = ModelVariable(type=v.type, variability="fixed", causality="parameter", initial="exact",
                           name=f"{name}.{nm}", start=start, description=description)
        variables.append(pv)
        mappings[pv] = [(c, v)]

    parameter(wiring.CONTROLLER, names.scalar_name(controller_fmu, "mode"), mode,
              "controller mode: 1 FTDSMC, 2 PD")
    for nm, value in scenario.expand(controller_fmu, wiring.controller_parameters(tau_applied)).items():
        parameter(wiring.CONTROLLER, nm, cast(names.Scalar, value), comp[wiring.CONTROLLER][1][nm].description)
    if thrusters_fmu is not None:
        for nm, value in scenario.expand(thrusters_fmu, dict(thruster_params or {})).items():
            parameter(wiring.THRUSTERS, nm, cast(names.Scalar, value),
                      comp[wiring.THRUSTERS][1][nm].description)

    connections = []
    for a, an, b, bn in wiring.scalar_connections(loop, fmus):
        ca, va = comp[a]
        cb, vb = comp[b]
        connections.append(Connection(ca, [va[an]], cb, [vb[bn]]))

    if tau_applied:
        model_name = "uuv_closed_loop_tau_applied_container"
        description = ("uuv_plant + uuv_controller + uuv_thrusters in fmpy's container FMU, thrusters "
                       "tau_alloc -> controller tau_applied")
    elif thrusters_fmu is not None:
        model_name = "uuv_closed_loop_thrusters_container"
        description = "uuv_plant + uuv_controller + uuv_thrusters in fmpy's container FMU"
    else:
        model_name = "uuv_closed_loop_container"
        description = "uuv_plant + uuv_controller in fmpy's container FMU"
    md = ModelDescription(
        fmiVersion="2.0",
        modelName=model_name,
        instantiationToken="{" + str(uuid.uuid5(uuid.NAMESPACE_URL, model_name)) + "}",
        description=description,
        generationTool="scripts/build_container.py (fmpy.container_fmu)",
        defaultExperiment=DefaultExperiment(startTime="0.0", stopTime=repr(float(t_end)), stepSize=repr(h)),
        coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=h),
        modelVariables=variables,
    )
    for i, v in enumerate(variables):
        if v in outputs:
            md.outputs.append(Unknown(index=i + 1, variable=v))
            md.initialUnknowns.append(Unknown(index=i + 1, variable=v))

    cfg = Configuration(parallelDoStep=False, modelDescription=md, components=[c for c, _ in comp.values()],
                        connections=connections, variableMappings=mappings)
    work = Path(tempfile.mkdtemp(prefix="uuv_container_"))
    try:
        tmp_fmu = work.parent / (work.name + ".fmu")
        create_container_fmu(cfg, work, tmp_fmu)
        _patch_connection_types(tmp_fmu)
        shutil.move(str(tmp_fmu), out_path)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return out_path
