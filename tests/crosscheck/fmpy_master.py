"""A small fixed-step FMI 2.0 co-simulation master on FMPy's FMU2Slave, written independently
of the C++ master in tools/cosim but following the same protocol, so that the two can be
compared number for number:

* time is an integer count of nanosecond ticks, t_k = k * h (never t += h in doubles);
* initialisation: fmi2SetupExperiment on every instance, then the parameter assignments, then
  fmi2EnterInitializationMode on every instance, then `passes` rounds of "read every connected
  output, then set every connected input" (values only), then fmi2ExitInitializationMode on every
  instance and one read of every connected output (values and, where used, first derivatives);
* Jacobi step: set every input from the outputs at t_k (and their first derivatives when the
  source has maxOutputDerivativeOrder >= 1 and the destination canInterpolateInputs), fmi2DoStep
  every instance from t_k over h, read every connected output;
* Gauss-Seidel step: the instances step one after the other in the given order, each seeing the
  newest outputs; an input whose source has already stepped gets the value at t_k and the secant
  slope over the step instead.

Only FMPy and the standard library are used. Each .fmu is extracted once with fmpy.extract and
its shared library is loaded once per instance by FMPy (the loader shares it).
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, field

import fmpy
from fmpy.fmi2 import FMU2Slave

TICKS_PER_SECOND = 1_000_000_000


def to_ticks(seconds: float, what: str) -> int:
    """Nearest nanosecond tick count of `seconds`; ValueError naming `what` when out of range."""
    ticks = seconds * TICKS_PER_SECOND
    if ticks != ticks or abs(ticks) > 9.0e18:
        raise ValueError(f"{what} = {seconds} s is not a finite time in range")
    return int(round(ticks))


def to_seconds(ticks: int) -> float:
    return ticks / TICKS_PER_SECOND


class MasterError(RuntimeError):
    """A master-level failure naming the instance, variable or time at fault."""


class Fmu:
    """One .fmu archive, extracted once; its model description read once."""

    def __init__(self, path: str):
        self.path = path
        self.description = fmpy.read_model_description(path)
        if self.description.coSimulation is None:
            raise MasterError(f"{path}: the FMU does not provide Co-Simulation")
        self.unzip_dir = fmpy.extract(path, unzipdir=tempfile.mkdtemp(prefix="xcheck-fmu-"))
        self.variables = {v.name: v for v in self.description.modelVariables}

    def variable(self, name: str):
        v = self.variables.get(name)
        if v is None:
            raise MasterError(f"{self.path}: no variable '{name}'")
        return v

    def cleanup(self) -> None:
        shutil.rmtree(self.unzip_dir, ignore_errors=True)


@dataclass
class Component:
    name: str
    fmu: Fmu
    slave: FMU2Slave
    input_links: list[int] = field(default_factory=list)
    output_links: list[int] = field(default_factory=list)


@dataclass
class Link:
    source: int
    destination: int
    source_vr: int
    destination_vr: int
    type: str  # Real, Integer, Boolean
    extrapolate: bool  # Real, source derivative order >= 1, destination interpolates


def _parse_value(var, text: str):
    """Converts the text of an assignment to the Python value of the variable's type."""
    t = var.type
    if t == "Real":
        return float(text)
    if t in ("Integer", "Enumeration"):
        return int(text)
    if t == "Boolean":
        low = text.strip().lower()
        if low in ("1", "true"):
            return True
        if low in ("0", "false"):
            return False
        raise MasterError(f"'{var.name}' = '{text}': not a Boolean (true/false/1/0)")
    return text


class Master:
    """Fixed-step master over FMU2Slave instances (see the module docstring for the protocol)."""

    def __init__(self):
        self.fmus: dict[str, Fmu] = {}
        self.components: list[Component] = []
        self.links: list[Link] = []
        self.link_value: list[float] = []
        self.link_previous: list[float] = []
        self.link_slope: list[float] = []
        self.now_ticks = 0
        self.running = False  # after fmi2ExitInitializationMode: fmi2Terminate is allowed

    # ---- set-up ----

    def add_component(self, name: str, fmu_path: str) -> int:
        if any(c.name == name for c in self.components):
            raise MasterError(f"component '{name}' added twice")
        fmu = self.fmus.get(fmu_path)
        if fmu is None:
            fmu = Fmu(fmu_path)
            self.fmus[fmu_path] = fmu
        md = fmu.description
        slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=fmu.unzip_dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        slave.instantiate(visible=False, loggingOn=False)
        self.components.append(Component(name, fmu, slave))
        return len(self.components) - 1

    def index_of(self, name: str) -> int:
        for i, c in enumerate(self.components):
            if c.name == name:
                return i
        raise MasterError(f"no component '{name}'")

    def component(self, name: str) -> Component:
        return self.components[self.index_of(name)]

    def connect(self, source: str, output: str, destination: str, input_: str) -> None:
        s, d = self.index_of(source), self.index_of(destination)
        sc, dc = self.components[s], self.components[d]
        sv, dv = sc.fmu.variable(output), dc.fmu.variable(input_)
        what = f"connection {source}.{output} -> {destination}.{input_}"
        if sv.causality != "output":
            raise MasterError(f"{what}: '{output}' has causality {sv.causality}, expected output")
        if dv.causality != "input":
            raise MasterError(f"{what}: '{input_}' has causality {dv.causality}, expected input")
        if sv.type != dv.type or sv.type == "String":
            raise MasterError(f"{what}: types {sv.type} and {dv.type} cannot be connected")
        for link in self.links:
            if link.destination == d and link.destination_vr == dv.valueReference:
                raise MasterError(f"{what}: input '{input_}' is driven twice")
        extrapolate = (
            sv.type == "Real"
            and sc.fmu.description.coSimulation.maxOutputDerivativeOrder >= 1
            and bool(dc.fmu.description.coSimulation.canInterpolateInputs)
        )
        self.links.append(Link(s, d, sv.valueReference, dv.valueReference, sv.type, extrapolate))
        dc.input_links.append(len(self.links) - 1)
        sc.output_links.append(len(self.links) - 1)
        self.link_value.append(0.0)
        self.link_previous.append(0.0)
        self.link_slope.append(0.0)

    # ---- variable access by name ----

    def set_from_text(self, component: str, variable: str, text: str) -> None:
        c = self.component(component)
        v = c.fmu.variable(variable)
        value = _parse_value(v, text)
        if v.type == "Real":
            c.slave.setReal([v.valueReference], [value])
        elif v.type in ("Integer", "Enumeration"):
            c.slave.setInteger([v.valueReference], [value])
        elif v.type == "Boolean":
            c.slave.setBoolean([v.valueReference], [value])
        else:
            c.slave.setString([v.valueReference], [value])

    def get_real(self, component: str, variable: str) -> float:
        c = self.component(component)
        v = c.fmu.variable(variable)
        if v.type != "Real":
            raise MasterError(f"{component}.{variable} is {v.type}, not Real")
        return c.slave.getReal([v.valueReference])[0]

    # ---- initialisation ----

    def enter_initialization(self, start_s: float, stop_s: float | None, assignments) -> None:
        """fmi2SetupExperiment on all, `assignments` ((component, variable, text), later ones
        win), fmi2EnterInitializationMode on all."""
        self.now_ticks = to_ticks(start_s, "start time")
        for c in self.components:
            c.slave.setupExperiment(startTime=start_s, stopTime=stop_s)
        for component, variable, text in assignments:
            self.set_from_text(component, variable, text)
        for c in self.components:
            c.slave.enterInitializationMode()

    def propagate(self, passes: int = 1) -> None:
        """`passes` rounds of: read all connected outputs, then set all connected inputs."""
        for _ in range(passes):
            for i in range(len(self.components)):
                self._read_outputs(i, self.link_previous, with_derivatives=False)
            self.link_value = list(self.link_previous)
            for i in range(len(self.components)):
                self._set_inputs(i, False, 1.0, None)

    def exit_initialization(self, extrapolate: bool) -> None:
        for c in self.components:
            c.slave.exitInitializationMode()
        self.running = True
        for i in range(len(self.components)):
            self._read_outputs(i, self.link_value, with_derivatives=extrapolate)

    # ---- stepping ----

    def _read_outputs(self, i: int, into: list[float], with_derivatives: bool) -> None:
        c = self.components[i]
        reals, real_links, deriv_vrs, deriv_links = [], [], [], []
        for l in c.output_links:
            link = self.links[l]
            if link.type == "Real":
                reals.append(link.source_vr)
                real_links.append(l)
                if link.extrapolate:
                    deriv_vrs.append(link.source_vr)
                    deriv_links.append(l)
            elif link.type == "Boolean":
                into[l] = float(c.slave.getBoolean([link.source_vr])[0])
            else:
                into[l] = float(c.slave.getInteger([link.source_vr])[0])
        if reals:
            for l, v in zip(real_links, c.slave.getReal(reals)):
                into[l] = v
        if with_derivatives and deriv_vrs:
            slopes = c.slave.getRealOutputDerivatives(deriv_vrs, [1] * len(deriv_vrs))
            for l, s in zip(deriv_links, slopes):
                self.link_slope[l] = s

    def _set_inputs(self, i: int, with_derivatives: bool, h_s: float, stepped) -> None:
        c = self.components[i]
        vrs, values, dvrs, slopes = [], [], [], []
        for l in c.input_links:
            link = self.links[l]
            if link.type == "Real":
                interpolate = with_derivatives and link.extrapolate
                source_ahead = stepped is not None and stepped[link.source]
                vrs.append(link.destination_vr)
                if interpolate and source_ahead:
                    values.append(self.link_previous[l])
                    dvrs.append(link.destination_vr)
                    slopes.append((self.link_value[l] - self.link_previous[l]) / h_s)
                else:
                    values.append(self.link_value[l])
                    if interpolate:
                        dvrs.append(link.destination_vr)
                        slopes.append(self.link_slope[l])
            elif link.type == "Boolean":
                c.slave.setBoolean([link.destination_vr], [self.link_value[l] != 0.0])
            else:
                c.slave.setInteger([link.destination_vr], [int(self.link_value[l])])
        if vrs:
            c.slave.setReal(vrs, values)
        if dvrs:
            c.slave.setRealInputDerivatives(dvrs, [1] * len(dvrs), slopes)

    def step(self, h_ticks: int, coupling: str = "jacobi", order=None, extrapolate=True) -> None:
        t = to_seconds(self.now_ticks)
        h_s = to_seconds(h_ticks)
        n = len(self.components)
        if coupling == "jacobi":
            for i in range(n):
                self._set_inputs(i, extrapolate, h_s, None)
            for i in range(n):
                self._do_step(i, t, h_s)
            for i in range(n):
                self._read_outputs(i, self.link_value, extrapolate)
        elif coupling == "gauss-seidel":
            sequence = list(range(n)) if not order else [self.index_of(x) for x in order]
            if sorted(sequence) != list(range(n)):
                raise MasterError("Gauss-Seidel order must name every component exactly once")
            self.link_previous = list(self.link_value)
            stepped = [False] * n
            for i in sequence:
                self._set_inputs(i, extrapolate, h_s, stepped)
                self._do_step(i, t, h_s)
                self._read_outputs(i, self.link_value, extrapolate)
                stepped[i] = True
        else:
            raise MasterError(f"coupling '{coupling}': expected jacobi or gauss-seidel")
        self.now_ticks += h_ticks

    def _do_step(self, i: int, t: float, h_s: float) -> None:
        c = self.components[i]
        try:
            c.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h_s)
        except Exception as e:  # FMPy raises FMICallException on fmi2Error/fmi2Fatal
            raise MasterError(f"{c.name}: fmi2DoStep at t = {t} s failed: {e}") from e

    def run(self, stop_ticks: int, h_ticks: int, **step_options) -> None:
        """Steps from now to `stop_ticks`; a last, shorter step lands exactly on it."""
        if h_ticks < 1:
            raise MasterError(f"step = {h_ticks} ns: must be at least one tick")
        while self.now_ticks < stop_ticks:
            self.step(min(h_ticks, stop_ticks - self.now_ticks), **step_options)

    # ---- tear-down ----

    def close(self) -> None:
        for c in self.components:
            if self.running:
                try:
                    c.slave.terminate()
                except Exception:
                    pass  # tearing down: the first error has been reported already
            try:
                c.slave.freeInstance()
            except Exception:
                pass
        self.components.clear()
        for fmu in self.fmus.values():
            fmu.cleanup()
        self.fmus.clear()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


# ---- SSP system structure (.ssd), read with the standard library ----

SSD_NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


@dataclass
class SsdSystem:
    components: list[tuple[str, str]]  # (name, resolved .fmu path), document order
    connections: list[tuple[str, str, str, str]]  # (start element, connector, end element, connector)
    parameters: list[tuple[str, str, str]]  # (component, variable, value text), document order


def read_ssd(path: str, fmu_dirs=(), require_fmus: bool = True) -> SsdSystem:
    """Components, connections and inline parameter bindings of an SSP 1.0 .ssd. A component's
    source is resolved relative to the .ssd, then by file name in each of `fmu_dirs`; with
    `require_fmus` false an unresolved source is kept as written."""
    import os
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    base = os.path.dirname(os.path.abspath(path))
    system = root.find("ssd:System", SSD_NS)
    if system is None:
        raise MasterError(f"{path}: no ssd:System")
    components, parameters, connections = [], [], []
    for comp in system.iterfind("ssd:Elements/ssd:Component", SSD_NS):
        name, source = comp.get("name"), comp.get("source", "")
        candidates = [os.path.join(base, source)] + [
            os.path.join(d, os.path.basename(source)) for d in fmu_dirs
        ]
        found = next((p for p in candidates if os.path.isfile(p)), None)
        if found is None and not require_fmus:
            found = source
        elif found is None:
            raise MasterError(f"{path}: component '{name}': '{source}' not found ({candidates})")
        components.append((name, found))
        for binding in comp.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", SSD_NS):
            if binding.get("source"):
                raise MasterError(f"{path}: component '{name}': external .ssv not supported")
            for p in binding.iterfind(
                "ssd:ParameterValues/ssv:ParameterSet/ssv:Parameters/ssv:Parameter", SSD_NS
            ):
                values = [child.get("value") for child in p if child.get("value") is not None]
                if len(values) != 1:
                    raise MasterError(f"{path}: {name}.{p.get('name')}: expected one value")
                parameters.append((name, p.get("name"), values[0]))
    for c in system.iterfind("ssd:Connections/ssd:Connection", SSD_NS):
        connections.append(
            (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        )
    return SsdSystem(components, connections, parameters)


def master_from_ssd(system: SsdSystem) -> Master:
    """A Master with the components and connections of `system` (parameters not yet applied)."""
    m = Master()
    try:
        for name, fmu in system.components:
            m.add_component(name, fmu)
        for s, so, d, di in system.connections:
            m.connect(s, so, d, di)
    except BaseException:
        m.close()
        raise
    return m
