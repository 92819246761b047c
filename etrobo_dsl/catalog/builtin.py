"""The built-in primitives: every element technology and control strategy of the seed.

This table is the single source of truth. Implementations (``etrobo_dsl.mechanisms``)
register against these names in the runtime; a test fails for an entry without one.
"""

from __future__ import annotations

from etrobo_dsl.catalog.spec import TRIKE_ONLY, Kind, ParamSpec, Primitive, RobotLimit
from etrobo_dsl.units import Dim

P = ParamSpec
STEER_MIN, STEER_MAX = RobotLimit("steer_limit_deg", negate=True), RobotLimit("steer_limit_deg")
POWER_MIN, POWER_MAX = RobotLimit("power_limit_pct", negate=True), RobotLimit("power_limit_pct")


def _power(name: str, default: float | None = None, doc: str = "", *, required: bool = False,
           signed: bool = True) -> ParamSpec:
    return P(name, Dim.PERCENT, default, required, POWER_MIN if signed else 0.0, POWER_MAX, doc=doc)


def _stand_steer() -> ParamSpec:
    """The front angle held while standing still (``stop``, ``wait``)."""
    return P("steer", Dim.ANGLE, 0.0, min=STEER_MIN, max=STEER_MAX,
             doc="front steering angle held while standing, + right")


ACTIONS: tuple[Primitive, ...] = (
    Primitive(
        "line_trace", Kind.ACTION,
        (P("edge", kind="enum", choices=("left", "right"), default="left",
           doc="which edge of the line to follow"),
         P("profile", kind="profile", doc="control profile (pid / advanced_pid); default: a built-in PID"),
         _power("speed", None, "base power; overrides the profile's max", signed=False),
         P("threshold", Dim.PERCENT, None, min=0.0, max=100.0,
           doc="edge threshold in % of the white-black span; default: calibration")),
        "Follow one edge of the line with a PID or Advanced-PID controller: the output "
        "becomes a wheel-speed difference; a trike's front steering angle follows the "
        "wheels' ratio (REQ03-06, REQ03-07).",
        completes=False, sensors=("light",), technology="line trace / Advanced PID"),
    Primitive(
        "drive", Kind.ACTION,
        (P("steer", Dim.ANGLE, 0.0, min=STEER_MIN, max=STEER_MAX, doc="front steering angle, + right",
           drives=TRIKE_ONLY),
         _power("left", required=True, doc="rear-left power"),
         _power("right", required=True, doc="rear-right power"),
         P("distance", Dim.LENGTH, None, min=0.0, doc="stop after this much travel (magnitude)"),
         P("time", Dim.TIME, None, min=0.0, doc="stop after this long")),
        "Open-loop drive: fixed wheel powers (and a trike's steering), for a distance or a "
        "time (seed Figure L: back up 0 deg, -30/-30 for 15 mm; turn 55 deg, 80/0 for 50 mm).",
        # mechanisms/running/drive.py stops only on one of them: without both it runs on
        completes=True, completes_when=("distance", "time"), technology="running mechanism"),
    Primitive(
        "straight", Kind.ACTION,
        (P("distance", Dim.LENGTH, None, True, doc="signed: negative drives backwards"),
         _power("speed", 50.0, "power magnitude", signed=False)),
        "Drive straight, holding the heading from odometry, for a signed distance.",
        completes=True, technology="self-position estimation"),
    Primitive(
        "turn", Kind.ACTION,
        (P("angle", Dim.ANGLE, None, True, doc="heading change, + = right"),
         _power("speed", 40.0, "outer wheel power", signed=False),
         P("steer", Dim.ANGLE, None, min=0.0, max=STEER_MAX, doc="steering magnitude; default: the limit",
           drives=TRIKE_ONLY)),
        "Turn as tightly as the robot can until the heading has changed by angle: a "
        "differential robot pivots on the spot (wheels opposite), a trike turns at full "
        "steering (its tightest radius).",
        completes=True, technology="self-position estimation"),
    Primitive(
        "circle_turn", Kind.ACTION,
        (P("angle", Dim.ANGLE, None, True, doc="heading change, + = right"),
         P("radius", Dim.LENGTH, None, True, min=0.0, doc="radius of the path of the robot's centre"),
         _power("speed", 50.0, "outer wheel power", signed=False)),
        "Steady-circle turn: inner/outer wheel ratio a/(a+d) for the radius (a trike steers "
        "to match; its steering limit bounds the radius).",
        completes=True, technology="steady-circle turning"),
    Primitive(
        "climb_step", Kind.ACTION,
        (_power("surge", 100.0, "power of the front-lifting surge", signed=False),
         P("surge_time", Dim.TIME, 0.25, min=0.0, doc="how long the surge lasts"),
         _power("low", 35.0, "power while squaring the rear wheels on the edge", signed=False),
         _power("climb", 100.0, "power that lifts the rear wheels", signed=False),
         P("stall", Dim.TIME, 0.2, min=0.0, doc="rear-wheel stop window"),
         P("climb_time", Dim.TIME, 0.6, min=0.0, doc="how long the climbing power is held")),
        "Step climbing by lifting the front wheel: full-power surge, low power until the "
        "rear wheels stop against the edge, then more power to climb (seed).",
        completes=True, sensors=("encoders",), technology="step climbing"),
    Primitive(
        "search_line", Kind.ACTION,
        (P("swing", Dim.ANGLE, 60.0, min=0.0, max=STEER_MAX, doc="swing width each side"),
         _power("speed", 30.0, "power while swinging", signed=False),
         P("first", kind="enum", choices=("left", "right"), default="left", doc="side to swing first")),
        "Line return: swing left and right until the line is seen (seed: 60 deg found it "
        "within one back-and-forth, 30/30).",
        completes=True, events=("line_found",), sensors=("light",), technology="line return"),
    Primitive(
        "read_barcode", Kind.ACTION,
        (P("bits", Dim.NUMBER, 8, min=1, max=16, doc="data bits"),
         P("bit_length", Dim.LENGTH, 30.0, min=1.0, doc="length of one bit"),
         P("lead", Dim.LENGTH, 50.0, min=0.0, doc="distance from here to the start bit"),
         _power("speed", 25.0, "slow, straight power", signed=False)),
        "Barcode reading: drive straight over start bit + data bits + stop bit, sample "
        "the light at every encoder step, decide each bit by the median (white 0, black "
        "1). Produces the obstacle layout (4 rows, one per column).",
        completes=True, produces="layout", sensors=("light", "encoders"),
        technology="barcode reading"),
    Primitive(
        "plan_route", Kind.ACTION,
        (P("layout", kind="value", required=True, doc="layout produced by read_barcode"),
         P("exit_side", kind="enum", choices=("left", "right"), default="right",
           doc="side of the area where the exit line is"),
         P("approach", Dim.LENGTH, 520.0, min=390.0,
           doc="from the rear axle where follow_route starts to the area's entry side"),
         P("board_width", Dim.LENGTH, 0.0, min=0.0,
           doc="width of a board the route starts on (0: none); the wheels stay on it"),
         P("board_gap", Dim.LENGTH, 0.0, min=0.0,
           doc="from that board's far end to the area's entry side"),
         P("room_left", Dim.LENGTH, 0.0, min=0.0,
           doc="free mat beside the area's left side the body may reach onto when no "
               "route exists inside the area (0: none)"),
         P("room_right", Dim.LENGTH, 0.0, min=0.0,
           doc="the same beside its right side"),
         P("back_out", Dim.LENGTH, 0.0, min=0.0,
           doc="how far the robot may reverse to back out of a dead end when no forward "
               "route exists (0: never)")),
        "Plan the path through the 4 x 4 grid: the sqrt(5) rule, first two columns "
        "trusted, column 1 corrected for an impossible layout; produces the route.",
        completes=True, produces="route", technology="route planning"),
    Primitive(
        "follow_route", Kind.ACTION,
        (P("route", kind="value", required=True, doc="route produced by plan_route"),
         P("cell", Dim.LENGTH, 260.0, min=1.0, doc="grid cell size"),
         _power("speed", 50.0, "power", signed=False)),
        "Drive a planned route: straights in straight cells, steady-circle turns where "
        "an obstacle must be avoided, switching per cell.",
        completes=True, sensors=("encoders",), technology="steady-circle turning"),
    Primitive(
        "escape", Kind.ACTION,
        (_power("power", 100.0, "escape power", signed=False),
         P("distance", Dim.LENGTH, 100.0, min=0.0, doc="how far to push")),
        "Emergency escape on contact: drive straight at full power (seed area II).",
        completes=True, technology="emergency escape"),
    Primitive(
        "stop", Kind.ACTION, (_stand_steer(),),
        "Stop the rear motors and set the front wheel to steer (default: centred); "
        "completes at once.", completes=True),
    Primitive(
        "wait", Kind.ACTION, (P("time", Dim.TIME, None, True, min=0.0, doc="how long"), _stand_steer()),
        "Stand still for a time with the front wheel at steer (default: centred, so the "
        "next line trace starts straight); seed Shinkansen: wait 1 s after the train.",
        completes=True),
    Primitive(
        "reanchor", Kind.ACTION,
        (P("course_distance", Dim.LENGTH, None, True, min=0.0, doc="known course distance here"),),
        "Re-anchor self-position at a detected landmark so odometry error does not "
        "accumulate (seed: corrected at each difficult section). Completes at once.",
        completes=True, technology="self-position estimation"),
)

CONDITIONS: tuple[Primitive, ...] = (
    Primitive("distance", Kind.CONDITION, (), "Signed travel since the state or section began.",
              value=Dim.LENGTH, sensors=("encoders",), technology="self-position estimation"),
    Primitive("course_distance", Kind.CONDITION, (), "Travel since the start (re-anchorable).",
              value=Dim.LENGTH, sensors=("encoders",), technology="self-position estimation"),
    Primitive("elapsed", Kind.CONDITION, (), "Time since the state or section began.", value=Dim.TIME),
    Primitive("run_time", Kind.CONDITION, (), "Time since the start of the run.", value=Dim.TIME),
    Primitive("heading", Kind.CONDITION, (), "Heading change since the state began, + right.",
              value=Dim.ANGLE, sensors=("encoders",), technology="self-position estimation"),
    Primitive("left_encoder", Kind.CONDITION, (), "Rear-left encoder since the state began.",
              value=Dim.ANGLE, sensors=("encoders",)),
    Primitive("right_encoder", Kind.CONDITION, (), "Rear-right encoder since the state began.",
              value=Dim.ANGLE, sensors=("encoders",)),
    Primitive("steering", Kind.CONDITION, (), "Measured front steering angle, + right.",
              value=Dim.ANGLE, sensors=("steering",), drives=TRIKE_ONLY),
    Primitive("sonar", Kind.CONDITION, (), "Sonar distance (255 cm = nothing).",
              value=Dim.LENGTH, sensors=("sonar",)),
    Primitive("light", Kind.CONDITION, (), "Normalised light, 0 % black .. 100 % white.",
              value=Dim.PERCENT, sensors=("light",), technology="light normalisation"),
    Primitive(
        "wheel_stall", Kind.CONDITION,
        (P("for", Dim.TIME, 0.2, min=0.0, doc="encoders unchanged this long"),
         _power("min_power", 10.0, "only while a wheel is driven at least this hard", signed=False)),
        "Rear-wheel stop detection: the rear encoders have not changed for a set time "
        "while driven (step, obstacle).",
        value="bool", sensor_event=True, sensors=("encoders",), technology="rear-wheel stop detection"),
    Primitive(
        "t_junction", Kind.CONDITION,
        (P("length", Dim.LENGTH, 15.0, min=0.0, doc="black seen over at least this much travel (a 20 mm line crossed gives 15-20 mm)"),),
        "T-junction: the sensor stays on black longer than crossing the line takes.",
        value="bool", sensor_event=True, sensors=("light",), technology="T-junction detection"),
    Primitive(
        "line_lost", Kind.CONDITION,
        (P("length", Dim.LENGTH, 40.0, min=0.0, doc="white seen over at least this much travel"),),
        "The line has not been seen over a travel distance.",
        value="bool", sensor_event=True, sensors=("light",), technology="line return"),
    Primitive(
        "line_found", Kind.CONDITION, (),
        "The sensor is on the line (normalised light below the threshold).",
        value="bool", sensor_event=True, sensors=("light",), technology="line return"),
    Primitive(
        "grey_marker", Kind.CONDITION,
        (P("length", Dim.LENGTH, 15.0, min=0.0, doc="grey seen over at least this much travel"),
         P("low", Dim.PERCENT, 25.0, min=0.0, max=100.0, doc="grey band, lower edge"),
         P("high", Dim.PERCENT, 75.0, min=0.0, max=100.0, doc="grey band, upper edge")),
        "A grey marker before a section: intermediate reflectance over a travel distance.",
        value="bool", sensor_event=True, sensors=("light",), technology="grey marker detection"),
    Primitive(
        "train_passed", Kind.CONDITION,
        (P("within", Dim.LENGTH, 300.0, min=0.0, doc="closer than this is the train"),
         P("clear", Dim.TIME, 0.1, min=0.0, doc="nothing closer for this long after it")),
        "The train was seen by the sonar and has gone by.",
        value="bool", sensor_event=True, sensors=("sonar",), technology="train detection"),
    Primitive("touched", Kind.CONDITION, (), "The touch button is pressed.",
              value="bool", sensor_event=True, sensors=("touch",)),
    Primitive("done", Kind.CONDITION, (), "The state's action has completed.", value="bool"),
)

CONTROLLERS: tuple[Primitive, ...] = (
    Primitive(
        "pid", Kind.CONTROLLER,
        (P("kp", Dim.NUMBER, None, True, min=0.0), P("ki", Dim.NUMBER, 0.0, min=0.0),
         P("kd", Dim.NUMBER, 0.0, min=0.0),
         _power("speed", 50.0, "base power", signed=False)),
        "Linear PID on the deviation between the threshold and the normalised light "
        "(REQ03-06); the output is added to one rear wheel and taken from the other.",
        technology="PID"),
    Primitive(
        "advanced_pid", Kind.CONTROLLER,
        (P("kp", Dim.NUMBER, None, True, min=0.0), P("ki", Dim.NUMBER, 0.0, min=0.0),
         P("kd", Dim.NUMBER, 0.0, min=0.0),
         _power("max", None, "both wheels' power on the threshold", required=True, signed=False),
         _power("high", None, "outer wheel's power at full deviation", required=True, signed=False),
         _power("low", None, "inner wheel's power at full deviation", required=True)),
        "The seed's Advanced PID: quadratic output v = max - (max - high|low)(u/u_full)^2, "
        "so both wheels run at max on the threshold and reach high/low at full deviation.",
        technology="Advanced PID"),
)

BUILTIN: tuple[Primitive, ...] = ACTIONS + CONDITIONS + CONTROLLERS
