"""Write target/fmu/closed_loop_container.fmu with fmpy's container FMU (fmpy 0.3.32).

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
the two doStep calls does not matter then).  The container should therefore reproduce the fmpy
master to round-off, provided the inner FMUs answer fmi2GetReal in initialization mode with
their initial outputs.  The container exposes as outputs the plant's eta/nu and the
controller's tau/e/s/eta_d, and the controller `mode` as an Integer parameter (start 1).
"""
from __future__ import annotations

import json
import shutil
import tempfile
import uuid
import zipfile
from pathlib import Path

from . import PathArg, names, scenario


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


def build_container(plant_fmu: PathArg, controller_fmu: PathArg, out_path: PathArg, mode: int = 1,
                    t_end: float = scenario.T_END, h: float = scenario.H) -> Path:
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import (CoSimulation, DefaultExperiment, ModelDescription,
                                        ModelVariable, Unknown)

    plant_fmu, controller_fmu = Path(plant_fmu), Path(controller_fmu)
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)

    md_p = read_model_description(str(plant_fmu))
    md_c = read_model_description(str(controller_fmu))
    vp = {v.name: v for v in md_p.modelVariables}
    vc = {v.name: v for v in md_c.modelVariables}
    plant = Component(name="plant", filename=plant_fmu, modelDescription=md_p)
    ctrl = Component(name="controller", filename=controller_fmu, modelDescription=md_c)
    comp = {"plant": (plant, vp), "controller": (ctrl, vc)}

    variables = [ModelVariable(type="Real", variability="continuous", causality="independent", name="time")]
    mappings = {}
    outputs = []

    def expose(component: str, fmu: PathArg, base: str) -> None:
        c, vs = comp[component]
        for nm in names.vector_names(fmu, base):
            mv = ModelVariable(type="Real", variability="continuous", causality="output",
                               initial="calculated", name=f"{component}.{nm}",
                               description=vs[nm].description)
            variables.append(mv)
            mappings[mv] = [(c, vs[nm])]
            outputs.append(mv)

    for base in ("eta", "nu"):
        expose("plant", plant_fmu, base)
    for base in ("tau", "e", "s", "eta_d"):
        expose("controller", controller_fmu, base)
    mode_name = names.scalar_name(controller_fmu, "mode")
    mode_var = ModelVariable(type="Integer", variability="fixed", causality="parameter",
                             initial="exact", name=f"controller.{mode_name}", start=str(int(mode)),
                             description="controller mode: 1 FTDSMC, 2 PD")
    variables.append(mode_var)
    mappings[mode_var] = [(ctrl, vc[mode_name])]

    connections = []
    for a, an, b, bn in names.wiring(plant_fmu, controller_fmu):
        ca, va = comp[a]
        cb, vb = comp[b]
        connections.append(Connection(ca, [va[an]], cb, [vb[bn]]))

    md = ModelDescription(
        fmiVersion="2.0",
        modelName="uuv_closed_loop_container",
        instantiationToken="{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "uuv_closed_loop_container")) + "}",
        description="uuv_plant + uuv_controller in fmpy's container FMU",
        generationTool="scripts/build_container.py (fmpy.container_fmu)",
        defaultExperiment=DefaultExperiment(startTime="0.0", stopTime=repr(float(t_end)), stepSize=repr(h)),
        coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=h),
        modelVariables=variables,
    )
    for i, v in enumerate(variables):
        if v in outputs:
            md.outputs.append(Unknown(index=i + 1, variable=v))
            md.initialUnknowns.append(Unknown(index=i + 1, variable=v))

    cfg = Configuration(parallelDoStep=False, modelDescription=md, components=[plant, ctrl],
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
