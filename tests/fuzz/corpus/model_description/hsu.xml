<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="hsu"
  guid="{5f31be90-dbec-819f-8abd-7279cc98a085}"
  description="Hydro-gas suspension unit with its trailing arm, one wheel station (Cranfield 2005 model: compressible oil, adiabatic gas behind a floating piston, two-stage damper valve with pre-orifice, cavitation)"
  author="hsu_vehicle project"
  version="0.1.0"
  generationTool="hsu_vehicle fmu_common"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="hsu"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg/s"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/><DisplayUnit name="mm/s" factor="1000"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.295779513082323"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/><DisplayUnit name="kJ" factor="0.001"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/><DisplayUnit name="bar" factor="1e-05"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="events of the simulation (initialization, solver restarts)"/>
    <Category name="logStatusWarning" description="messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="messages with status fmi2Discard (a step the importer may retry; always sent)"/>
    <Category name="logStatusError" description="messages with status fmi2Error (always sent)"/>
    <Category name="logStatusFatal" description="messages with status fmi2Fatal (always sent)"/>
    <Category name="logDebug" description="debugging detail"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="wheelTravel" valueReference="1" description="delta, wheel travel relative to the hull, bump positive, 0 at full rebound" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="wheelTravelRate" valueReference="2" description="d delta/dt" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="stroke" valueReference="3" description="x, main-piston stroke into the cylinder (rig mode only), 0 at full rebound" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="strokeRate" valueReference="4" description="u = dx/dt (rig mode only)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="wheelForce" valueReference="100" description="vertical force at the wheel station, P1*ap1*dx/ddelta plus stop forces; positive pushes the hull up" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="strutForce" valueReference="101" description="P1*ap1 along the unit&apos;s axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="pistonStroke" valueReference="102" description="x, main-piston stroke" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="pistonVelocity" valueReference="103" description="u, main-piston velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="p1" valueReference="104" description="oil pressure at the main piston (chamber 1, gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="p2" valueReference="105" description="oil pressure at the floating piston (chamber 2, gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="p3" valueReference="106" description="gas pressure (chamber 3, gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="deltaP" valueReference="107" description="p1 - p2 across the damper valve" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="massFlow" valueReference="108" description="oil mass flow through the damper valve, chamber 1 -&gt; 2 positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg/s"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="floatingPistonPosition" valueReference="109" description="y, floating-piston displacement towards the gas end" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="valveLift" valueReference="110" description="h of the spring-loaded valve that is open (0 when closed)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="cavitating" valueReference="111" description="p1 held at the cavitation floor" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="dissipatedEnergy" valueReference="112" description="integral of deltaP*Q dt since initialisation" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="transferredMass" valueReference="113" description="M, oil mass transferred from chamber 1 to chamber 2 since the reference state" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="leverRatio" valueReference="114" description="dx/ddelta of the trailing arm" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="stopForce" valueReference="115" description="bump/rebound stop force at the wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="beyondStop" valueReference="116" description="wheel travel outside [0, maximum travel]: a stop is in contact" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="rigMode" valueReference="900" description="false: driven by wheelTravel; true: driven by stroke (the paper&apos;s rig)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="valveCharacteristic" valueReference="901" description="empty: the built-in valve law; otherwise a measured deltaP -&gt; flow table replacing it: CSV text with columns &apos;deltaP [Pa]&apos; and &apos;massFlow [kg/s]&apos; or &apos;volumeFlow [m^3/s]&apos;, or the name of such a file in resources/" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="useLookupTables" valueReference="902" description="true: the paper&apos;s look-up tables (floating piston, valve resistance, kinematics; shipped in resources/); false: the exact relations" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="chargePressure" valueReference="1000" description="P0, gauge pressure of all chambers at rebound" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="7500000"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="oilDensity" valueReference="1001" description="rho0, oil density at P0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="860"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="bulkModulus" valueReference="1002" description="Ke, effective bulk modulus" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="1.2e+09"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="gasGamma" valueReference="1003" description="gamma, adiabatic index" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1.4"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="cavitationPressure" valueReference="1004" description="Pcav, floor of p1 (gauge)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="pistonDiameter" valueReference="1005" description="D1, main-piston bore" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.12"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="floatingPistonDiameter" valueReference="1006" description="D2 = D3, floating-piston bore" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.12"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="oilLength1" valueReference="1007" description="L1, chamber-1 length at rebound" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.12"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="oilLength2" valueReference="1008" description="L2, chamber-2 length at rebound" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.03"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="gasLength" valueReference="1009" description="L3, gas length at rebound" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="dischargeCoefficient" valueReference="1010" description="Cd, pre-orifice" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" start="0.61"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="seatDischargeCoefficient" valueReference="1011" description="Cd_s, valve-seat curtain" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="preOrificeDiameter" valueReference="1012" description="dv1, damper pre-orifice" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.003"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="valveSeatDiameter" valueReference="1013" description="dv2, valve seat" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.016"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="valveCrackPressure" valueReference="1014" description="Psp, first-stage preload" causality="parameter" variability="tunable" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="2e+05"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="valveSpringRate" valueReference="1015" description="kv, first-stage spring rate" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" start="250000"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="valveFirstStageLift" valueReference="1016" description="h1, first-stage stop (&lt;0: single stage)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" displayUnit="mm" start="3e-04"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="valveSecondStagePressure" valueReference="1017" description="P2nd, second-stage lift" causality="parameter" variability="tunable" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="4e+06"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="valveSecondStageSpringRate" valueReference="1018" description="kv2, second stage" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" start="754000"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="valveMaxLift" valueReference="1019" description="hmax, valve lift at its stop" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.003"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="laminarPressureDrop" valueReference="1020" description="dP_lam, laminar regularisation" causality="parameter" variability="tunable" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="50000"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="armLength" valueReference="1021" description="Rw, axle-arm length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.5"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="crankLength" valueReference="1022" description="c, crank length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="armAngleRebound" valueReference="1023" description="alpha_r, arm angle below horizontal" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.6981317007977318"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="armRotationMax" valueReference="1024" description="theta_max, arm rotation rebound -&gt; bump" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.8726646259971648"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="crankAxisAngle" valueReference="1025" description="eta, crank-to-HSU-axis angle at rebound" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="2.007128639793479"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="stopStiffness" valueReference="1026" description="bump/rebound stop stiffness on delta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="5e+06"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
