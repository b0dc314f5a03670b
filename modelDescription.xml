<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="suspension"
  guid="{8ef88399-66a0-5c68-88fc-584f7205d329}"
  description="Nonlinear 7-DOF full-car suspension with a spring, damper or tyre fault (Table 1 of the paper)"
  version="0.1.0"
  generationTool="fmu-export 0.1.0"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <ModelExchange
    modelIdentifier="suspension"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"
    completedIntegratorStepNotNeeded="false"/>
  <CoSimulation
    modelIdentifier="suspension"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N/m3">
      <BaseUnit kg="1" m="-2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit rad="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Time events: the fault appears, a wheel reaches the road step"/>
    <Category name="logStatusError" description="Why a call returned fmi2Error"/>
    <Category name="logCalls" description="Every FMI function call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="40" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="M" valueReference="0" description="Body (sprung) mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="1000" min="0.001" max="100000"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="m1" valueReference="1" description="Unsprung mass, front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="25" min="0.001" max="10000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="m2" valueReference="2" description="Unsprung mass, front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="25" min="0.001" max="10000"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="m3" valueReference="3" description="Unsprung mass, rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="45" min="0.001" max="10000"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="m4" valueReference="4" description="Unsprung mass, rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="45" min="0.001" max="10000"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Ix" valueReference="5" description="Roll inertia of the body" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="550" min="0.001" max="1000000"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Iy" valueReference="6" description="Pitch inertia of the body" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="1848" min="0.001" max="1000000"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="k1" valueReference="7" description="Linear spring stiffness, front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="15000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="k2" valueReference="8" description="Linear spring stiffness, front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="15000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="k3" valueReference="9" description="Linear spring stiffness, rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="17000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="k4" valueReference="10" description="Linear spring stiffness, rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="17000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="kn1" valueReference="11" description="Cubic spring stiffness, front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m3" start="15000" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="kn2" valueReference="12" description="Cubic spring stiffness, front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m3" start="15000" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="kn3" valueReference="13" description="Cubic spring stiffness, rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m3" start="17000" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="kn4" valueReference="14" description="Cubic spring stiffness, rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m3" start="17000" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="be1" valueReference="15" description="Damping in extension (deflection rate &gt; 0), front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="be2" valueReference="41" description="Damping in extension (deflection rate &gt; 0), front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="be3" valueReference="42" description="Damping in extension (deflection rate &gt; 0), rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="be4" valueReference="43" description="Damping in extension (deflection rate &gt; 0), rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="bc1" valueReference="16" description="Damping in compression (deflection rate &lt;= 0), front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="bc2" valueReference="44" description="Damping in compression (deflection rate &lt;= 0), front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="bc3" valueReference="45" description="Damping in compression (deflection rate &lt;= 0), rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="bc4" valueReference="46" description="Damping in compression (deflection rate &lt;= 0), rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="1000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="kt1" valueReference="17" description="Tyre stiffness, front left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="250000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="kt2" valueReference="18" description="Tyre stiffness, front right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="250000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="kt3" valueReference="19" description="Tyre stiffness, rear left" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="250000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="kt4" valueReference="20" description="Tyre stiffness, rear right" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="250000" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="a" valueReference="21" description="Centre of gravity to front axle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.2" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="b" valueReference="22" description="Centre of gravity to rear axle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.4" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="c" valueReference="23" description="Centre of gravity to left wheels" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.7" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="d" valueReference="24" description="Centre of gravity to right wheels" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.8" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="fault_corner" valueReference="26" description="Corner whose spring or damper weakens: 1 front left, 2 front right, 3 rear left, 4 rear right" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="4"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="fault_component" valueReference="40" description="What weakens: 1 the spring (k and kn), 2 the damper (be and bc), 3 the tyre (kt)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="3"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="fault_reduction" valueReference="27" description="Fraction of the spring's k and kn, the damper's be and bc, or the tyre's kt lost from fault_time on" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="fault_time" valueReference="28" description="Instant the fault appears" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="20" min="0" max="10000000"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="road_amplitude" valueReference="29" description="Amplitude of the sine road" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.005" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="road_wavelength" valueReference="30" description="Wavelength of the sine road" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5" min="0.01" max="10000"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="step_height" valueReference="31" description="Height of the road step (negative: a step down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="step_time" valueReference="32" description="Instant the front wheels reach the step; the rear ones meet it a + b further along the road" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="22" min="0" max="10000000"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="solver_step" valueReference="33" description="Fixed internal RK4 step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001" min="0.000001" max="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="road_class" valueReference="34" description="ISO 8608 roughness added to the road: 0 none, 1..8 classes A-H (Gd(n0) = 16e-6 * 4^(class - 1) m3)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="8"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="road_gd0" valueReference="35" description="ISO 8608 roughness by its displacement PSD at n0 = 0.1 cycles/m, used when road_class = 0; 0: none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="road_seed" valueReference="36" description="Seed of the roughness' random phases; the left and right tracks are independent" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="road_built_in" valueReference="39" description="Whether the built-in road (sine, step, roughness) is under the wheels; false: only the road_ext inputs, a road from outside" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="start_on_road" valueReference="47" description="Whether the run starts at rest on the road, with no drop onto it: every wheel on the road under it, the body in static equilibrium on its springs; false (the paper's runs): every state zero, a car dropped onto the road" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="run_in" valueReference="48" description="Time the car drives the road before the run starts, from its start (on the road or dropped), so that the run starts in the state of a car that has been driving; 0: none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0" min="0" max="200000"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="seat_x" valueReference="37" description="Driver's seat ahead of the centre of gravity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3" min="-10" max="10"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="seat_y" valueReference="38" description="Driver's seat to the left of the centre of gravity (negative: to the right)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.35" min="-10" max="10"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="V" valueReference="108" description="Forward speed; the road is read at the distance travelled, the rear wheels a + b behind the front ones" causality="input" variability="continuous">
      <Real unit="m/s" start="10" min="0.1" max="100"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="road_ext1" valueReference="100" description="Added to the road height under the front-left wheel" causality="input" variability="continuous">
      <Real unit="m" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="road_ext2" valueReference="101" description="Added to the road height under the front-right wheel" causality="input" variability="continuous">
      <Real unit="m" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="road_ext3" valueReference="102" description="Added to the road height under the rear-left wheel" causality="input" variability="continuous">
      <Real unit="m" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="road_ext4" valueReference="103" description="Added to the road height under the rear-right wheel" causality="input" variability="continuous">
      <Real unit="m" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="f1" valueReference="104" description="Actuator force, front left (pushes body up, wheel down)" causality="input" variability="continuous">
      <Real unit="N" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="f2" valueReference="105" description="Actuator force, front right" causality="input" variability="continuous">
      <Real unit="N" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="f3" valueReference="106" description="Actuator force, rear left" causality="input" variability="continuous">
      <Real unit="N" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="f4" valueReference="107" description="Actuator force, rear right" causality="input" variability="continuous">
      <Real unit="N" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="z" valueReference="200" description="Body heave at the centre of gravity, up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="theta" valueReference="201" description="Body pitch" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="phi" valueReference="202" description="Body roll" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="y1" valueReference="203" description="Unsprung height, front left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="y2" valueReference="204" description="Unsprung height, front right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="y3" valueReference="205" description="Unsprung height, rear left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="y4" valueReference="206" description="Unsprung height, rear right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="acc_body" valueReference="207" description="Body heave acceleration z''" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="acc_corner1" valueReference="208" description="Sprung-mass acceleration above the front-left wheel (the paper's measured signal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="acc_corner2" valueReference="209" description="Sprung-mass acceleration above the front-right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="acc_corner3" valueReference="210" description="Sprung-mass acceleration above the rear-left wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="acc_corner4" valueReference="211" description="Sprung-mass acceleration above the rear-right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="acc_wheel1" valueReference="212" description="Unsprung-mass acceleration, front left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="acc_wheel2" valueReference="213" description="Unsprung-mass acceleration, front right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="acc_wheel3" valueReference="214" description="Unsprung-mass acceleration, rear left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="acc_wheel4" valueReference="215" description="Unsprung-mass acceleration, rear right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="defl1" valueReference="216" description="Suspension deflection D1 = body corner height - wheel height, front left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="defl2" valueReference="217" description="Suspension deflection, front right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="defl3" valueReference="218" description="Suspension deflection, rear left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="defl4" valueReference="219" description="Suspension deflection, rear right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="road1" valueReference="220" description="Road height under the front-left wheel, input included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="road2" valueReference="221" description="Road height under the front-right wheel, input included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="road3" valueReference="222" description="Road height under the rear-left wheel, input included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="road4" valueReference="223" description="Road height under the rear-right wheel, input included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="acc_seat" valueReference="224" description="Vertical body acceleration under the driver's seat (seat_x, seat_y), for ISO 2631-1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="vel_corner1" valueReference="225" description="Vertical velocity of the body above the wheel, front left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="vel_corner2" valueReference="226" description="Vertical velocity of the body above the wheel, front right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="vel_corner3" valueReference="227" description="Vertical velocity of the body above the wheel, rear left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="vel_corner4" valueReference="228" description="Vertical velocity of the body above the wheel, rear right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="defl_rate1" valueReference="229" description="Suspension deflection rate (body corner velocity - wheel velocity), front left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="defl_rate2" valueReference="230" description="Suspension deflection rate (body corner velocity - wheel velocity), front right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="defl_rate3" valueReference="231" description="Suspension deflection rate (body corner velocity - wheel velocity), rear left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="defl_rate4" valueReference="232" description="Suspension deflection rate (body corner velocity - wheel velocity), rear right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="v_z" valueReference="300" description="Body heave velocity z' (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="v_theta" valueReference="301" description="Body pitch rate theta' (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="v_phi" valueReference="302" description="Body roll rate phi' (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="v_y1" valueReference="303" description="Unsprung velocity y1', front left (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="v_y2" valueReference="304" description="Unsprung velocity y2', front right (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="v_y3" valueReference="305" description="Unsprung velocity y3', rear left (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="v_y4" valueReference="306" description="Unsprung velocity y4', rear right (a continuous state)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="der(z)" valueReference="310" description="Derivative of z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="58"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="der(theta)" valueReference="311" description="Derivative of theta" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="59"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="der(phi)" valueReference="312" description="Derivative of phi" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="60"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="der(y1)" valueReference="313" description="Derivative of y1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="61"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="der(y2)" valueReference="314" description="Derivative of y2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="62"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="der(y3)" valueReference="315" description="Derivative of y3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="63"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="der(y4)" valueReference="316" description="Derivative of y4" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="64"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="der(v_z)" valueReference="317" description="Derivative of v_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="91"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="der(v_theta)" valueReference="318" description="Derivative of v_theta" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="92"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="der(v_phi)" valueReference="319" description="Derivative of v_phi" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="93"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="der(v_y1)" valueReference="320" description="Derivative of v_y1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="94"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="der(v_y2)" valueReference="321" description="Derivative of v_y2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="95"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(v_y3)" valueReference="322" description="Derivative of v_y3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="96"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="der(v_y4)" valueReference="323" description="Derivative of v_y4" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="97"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
    </Outputs>
    <Derivatives>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
