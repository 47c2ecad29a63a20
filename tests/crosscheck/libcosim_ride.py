#!/usr/bin/env python3
"""Runs the project's SSP system (tools/cosim/ride.ssd) with a second, independent master:
libcosim (Open Simulation Platform) through its Python wrapper libcosimpy, and prints the hull's
final driverWeightedRms and the wall time as JSON.

libcosim's SSP loader reads one .ssd next to its FMUs, with the fixed prefixes ssd:, ssc:, ssv:,
and applies only the first parameter set of each component. So the script builds a temporary
folder holding a rewritten copy of the .ssd and the FMUs:
  * each component's source becomes the bare file name of the FMU, copied from --fmu-dir
    (or resolved relative to the .ssd);
  * all inline parameter sets of a component are merged into one (later values win, as in the
    project's master), then the --set / --orifice-mm / --ground-velocity assignments and the
    sweep's stop time are merged on top;
  * ssd:DefaultExperiment gets the OSP annotation for a fixed-step algorithm with the requested
    step and one worker thread.
Every parameter that was bound is read back after the run and compared with the requested
value, because libcosim only logs a warning when a binding cannot be applied.

Time in libcosim is an integer count of nanoseconds.

Usage: libcosim_ride.py --ssd ride.ssd --fmu-dir build/fmus [--step 0.001] [--stop-time T]
                        [--orifice-mm D] [--ground-velocity V] [--set comp.var=value]...
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fmpy_vehicle  # noqa: E402

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)

HSU_COMPONENTS = [f"hsu{i}" for i in range(1, 7)]
HULL = "hull"
TICKS_PER_SECOND = 1_000_000_000


class SetupError(RuntimeError):
    pass


def q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def vehicle_assignments(args, fmus: dict) -> list[tuple[str, str, str]]:
    """The vehicle options as assignments on top of the .ssd's bindings, in the project's
    master's order (--set, then the sweep variables)."""
    return fmpy_vehicle.expand_sets(args.set, fmus[HSU_COMPONENTS[0]], fmus[HULL]) + (
        fmpy_vehicle.option_assignments(args)
    )


def vehicle_static_setup(args, fmus: dict) -> tuple[float, float]:
    """(δ_s, stop time) of the project's master's initialisation, computed with FMPy instances
    of the same FMUs (libcosim has no hook for the secant iteration in initialisation mode)."""
    ns = argparse.Namespace(
        ssd=args.ssd, hsu=fmus[HSU_COMPONENTS[0]], hull=fmus[HULL], orifice_mm=args.orifice_mm,
        ground_velocity=args.ground_velocity, set=args.set, gravity=args.gravity,
        stop_time=args.stop_time)
    return fmpy_vehicle.static_setup(ns)


def model_variables(fmu_path: str) -> dict:
    import fmpy

    md = fmpy.read_model_description(fmu_path)
    return {v.name: v for v in md.modelVariables}


def ssv_element_for(var, value_text: str) -> ET.Element:
    t = var.type
    if t == "Real":
        e = ET.Element(q("ssv", "Real"), {"value": repr(float(value_text))})
    elif t in ("Integer", "Enumeration"):
        e = ET.Element(q("ssv", "Integer"), {"value": str(int(value_text))})
    elif t == "Boolean":
        low = value_text.strip().lower()
        if low not in ("true", "false", "1", "0"):
            raise SetupError(f"'{var.name}' = '{value_text}': not a Boolean")
        e = ET.Element(q("ssv", "Boolean"), {"value": "true" if low in ("true", "1") else "false"})
    else:
        e = ET.Element(q("ssv", "String"), {"value": value_text})
    return e


def value_text_of(parameter: ET.Element) -> tuple[str, str]:
    """(type, value text) of an ssv:Parameter element."""
    for t in ("Real", "Integer", "Boolean", "String", "Enumeration"):
        e = parameter.find(f"ssv:{t}", NS)
        if e is not None:
            return t, e.get("value", "")
    raise SetupError(f"parameter '{parameter.get('name')}' has no supported value element")


def resolve_fmus(args) -> dict:
    """{component: .fmu path}: each source by its file name in --fmu-dir, else relative to the
    .ssd."""
    root = ET.parse(args.ssd).getroot()
    ssd_dir = os.path.dirname(os.path.abspath(args.ssd))
    fmus = {}
    for comp in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
        name, source = comp.get("name"), comp.get("source", "")
        candidates = ([os.path.join(args.fmu_dir, os.path.basename(source))] if args.fmu_dir else []) + [
            os.path.join(ssd_dir, source)
        ]
        path = next((p for p in candidates if os.path.isfile(p)), None)
        if path is None:
            raise SetupError(f"{args.ssd}: component '{name}': FMU '{source}' not found in {candidates}")
        fmus[name] = path
    return fmus


def build_ssp_folder(args, folder: str, assignments, stop_time: float) -> tuple[str, dict, dict]:
    """Writes the rewritten SystemStructure.ssd and the FMUs into `folder`.
    Returns (ssd path, {component: fmu path}, {(component, variable): (variable, requested text)})."""
    tree = ET.parse(args.ssd)
    root = tree.getroot()
    if root.tag != q("ssd", "SystemStructureDescription"):
        raise SetupError(f"{args.ssd}: root element is {root.tag}, not ssd:SystemStructureDescription")
    system = root.find("ssd:System", NS)
    elements = system.find("ssd:Elements", NS) if system is not None else None
    if elements is None:
        raise SetupError(f"{args.ssd}: no ssd:System/ssd:Elements")
    fmus = resolve_fmus(args)

    components, bound = {}, {}
    copied = {}
    for comp in elements.findall("ssd:Component", NS):
        name = comp.get("name")
        path = fmus[name]
        base = os.path.basename(path)
        if base not in copied:
            shutil.copyfile(path, os.path.join(folder, base))
            copied[base] = path
        elif os.path.abspath(copied[base]) != os.path.abspath(path):
            raise SetupError(f"two different FMUs named {base}")
        comp.set("source", base)
        # merge all parameter sets into one, in document order (later ones win)
        values: dict[str, tuple[str, str]] = {}
        bindings = comp.find("ssd:ParameterBindings", NS)
        if bindings is not None:
            for binding in bindings.findall("ssd:ParameterBinding", NS):
                if binding.get("source"):
                    raise SetupError(f"{args.ssd}: component '{name}': external .ssv bindings are not supported here")
                for p in binding.findall("ssd:ParameterValues/ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS):
                    values[p.get("name")] = value_text_of(p)
            comp.remove(bindings)
        components[name] = (comp, values)

    variables = {path: model_variables(path) for path in set(fmus.values())}
    for component, variable, text in assignments:
        if component not in components:
            raise SetupError(f"--set {component}.{variable}: no component '{component}' in {args.ssd}")
        var = variables[fmus[component]].get(variable)
        if var is None:
            raise SetupError(f"--set {component}.{variable}: no such variable in {fmus[component]}")
        components[component][1][variable] = (var.type, text)

    for name, (comp, values) in components.items():
        if not values:
            continue
        bindings = ET.SubElement(comp, q("ssd", "ParameterBindings"))
        binding = ET.SubElement(bindings, q("ssd", "ParameterBinding"))
        pv = ET.SubElement(binding, q("ssd", "ParameterValues"))
        pset = ET.SubElement(pv, q("ssv", "ParameterSet"), {"version": "1.0", "name": "xcheck"})
        params = ET.SubElement(pset, q("ssv", "Parameters"))
        for variable, (_type, text) in values.items():
            var = variables[fmus[name]].get(variable)
            if var is None:
                raise SetupError(f"{args.ssd}: component '{name}': parameter '{variable}' is not in {fmus[name]}")
            p = ET.SubElement(params, q("ssv", "Parameter"), {"name": variable})
            p.append(ssv_element_for(var, text))
            bound[(name, variable)] = (var, text)
        # libcosim wants ParameterBindings to come after Connectors (schema order)
        comp.remove(bindings)
        connectors = comp.find("ssd:Connectors", NS)
        comp.insert(list(comp).index(connectors) + 1 if connectors is not None else 0, bindings)

    # fixed-step algorithm, one worker thread
    experiment = root.find("ssd:DefaultExperiment", NS)
    if experiment is None:
        experiment = ET.SubElement(root, q("ssd", "DefaultExperiment"))
    experiment.set("startTime", "0.0")
    experiment.set("stopTime", repr(stop_time))
    for old in experiment.findall("ssd:Annotations", NS):
        experiment.remove(old)
    annotations = ET.SubElement(experiment, q("ssd", "Annotations"))
    annotation = ET.SubElement(annotations, q("ssc", "Annotation"), {"type": "com.opensimulationplatform"})
    algorithm = ET.SubElement(annotation, q("osp", "Algorithm"))
    ET.SubElement(
        algorithm,
        q("osp", "FixedStepAlgorithm"),
        {"baseStepSize": repr(args.step), "numWorkerThreads": "1"},
    )
    ssd_path = os.path.join(folder, "SystemStructure.ssd")
    tree.write(ssd_path, xml_declaration=True, encoding="UTF-8")
    return ssd_path, fmus, bound


def run(args, assignments=None, reads=None) -> dict:
    """Runs the .ssd of `args` with libcosim. `assignments` ((component, variable, text)) default
    to the vehicle options of `args`; `reads` ((component, variable)) are read at the end, by
    default the hull's ride metrics."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        from libcosimpy._internal import get_last_error_message
    except ImportError as e:
        raise SetupError(f"libcosimpy cannot be imported: {e}") from e

    log_output_level(CosimLogLevel.WARNING)
    folder = tempfile.mkdtemp(prefix="xcheck-ssp-")
    try:
        result = {"master": "libcosim (libcosimpy)", "step_s": args.step}
        stop_time = args.stop_time
        if assignments is None:
            assignments = vehicle_assignments(args, resolve_fmus(args))
            if not args.no_static:
                t0 = time.perf_counter()
                delta_s, stop_time = vehicle_static_setup(args, resolve_fmus(args))
                result["static_setup_wall_time_s"] = time.perf_counter() - t0
                result["static_wheel_travel_m"] = delta_s
                assignments.append((HULL, "staticWheelTravel", repr(delta_s)))
        if stop_time is None:
            raise SetupError("no stop time: give --stop-time")
        ssd_path, fmus, bound = build_ssp_folder(args, folder, assignments, stop_time)
        start = time.perf_counter()
        try:
            execution = CosimExecution.from_ssp_file(folder)
        except AssertionError as e:
            raise SetupError(f"libcosim cannot load {ssd_path}: {get_last_error_message()}") from e
        observer = CosimObserver.create_last_value()
        if not execution.add_observer(observer):
            raise SetupError("libcosim: cannot add the last-value observer")
        step_ticks = int(round(args.step * TICKS_PER_SECOND))
        stop_ticks = int(round(stop_time * TICKS_PER_SECOND))
        if stop_ticks % step_ticks != 0:
            raise SetupError(f"stop time {stop_time} s is not a whole number of {args.step} s steps")
        steps = stop_ticks // step_ticks
        if not execution.step(steps):
            raise SetupError(f"libcosim: stepping failed: {get_last_error_message()}")
        wall = time.perf_counter() - start
        status = execution.status()

        index = {info.name.decode(): info.index for info in execution.slave_infos()}
        refs = {}
        for name, i in index.items():
            refs[name] = {v.name.decode(): v for v in execution.slave_variables(i)}

        def read_real(component: str, variable: str) -> float:
            v = refs[component][variable]
            return observer.last_real_values(index[component], [v.reference])[0]

        # every requested binding must have reached the FMU
        mismatches = []
        for (component, variable), (var, text) in bound.items():
            if var.type != "Real":
                continue
            got = read_real(component, variable)
            want = float(text)
            if abs(got - want) > 1e-12 * max(1.0, abs(want)):
                mismatches.append(f"{component}.{variable} = {got}, requested {want}")
        if mismatches:
            raise SetupError("libcosim did not apply: " + "; ".join(mismatches))

        result.update({
            "stop_time_s": status.current_time / TICKS_PER_SECOND,
            "steps": steps,
            "wall_time_s": wall,
        })
        if reads is None:
            result["driverWeightedRms"] = read_real(HULL, "driverWeightedRms")
            reads = [(HULL, v) for v in ("driverVdv", "heave", "pitch") if v in refs.get(HULL, {})]
        for component, variable in reads:
            if component not in refs or variable not in refs[component]:
                raise SetupError(f"libcosim: no variable {component}.{variable}")
            result[f"{component}.{variable}"] = read_real(component, variable)
        return result
    finally:
        if not args.keep:
            shutil.rmtree(folder, ignore_errors=True)
        else:
            print(f"kept {folder}", file=sys.stderr)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ssd", required=True, help="the system structure (tools/cosim/ride.ssd)")
    p.add_argument("--fmu-dir", help="folder holding the FMUs named in the .ssd (build/fmus)")
    p.add_argument("--step", type=float, default=1e-3, help="communication step, s")
    p.add_argument("--stop-time", type=float, help="stop time, s (default: the hull's sweepDuration)")
    p.add_argument("--orifice-mm", type=float, help="preOrificeDiameter of every HSU, mm")
    p.add_argument("--ground-velocity", type=float, help="hull groundVelocityAmplitude, m/s")
    p.add_argument("--set", action="append", metavar="[COMP.]VAR=VALUE",
                   help="any other parameter (no component: the hull)")
    p.add_argument("--gravity", type=float, default=9.81, help="g for the static load, m/s2")
    p.add_argument("--no-static", action="store_true",
                   help="keep the hull's staticWheelTravel instead of solving for it")
    p.add_argument("--keep", action="store_true", help="keep the temporary SSP folder")
    args = p.parse_args(argv)
    if not args.step > 0 or (args.stop_time is not None and not args.stop_time > 0):
        p.error("--step and --stop-time must be positive")
    try:
        result = run(args)
    except (SetupError, fmpy_vehicle.MasterError) as e:
        print(f"libcosim_ride.py: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
