"""The pymunk part of the world: obstacles, the train, the robot's footprint, the sonar.

Only collisions and ray casts need pymunk, so the robot's motion is integrated by the
robot model and its footprint is placed here only when it is near something it could
touch (the caller decides, from a coarse zone grid). Obstacles are static shapes; the
train is a chain of kinematic cars moved along its track; the robot is a kinematic box
kept out of the space (it queries the space, it is never hit by its own sonar).
"""

from __future__ import annotations

import math

import pymunk

from etrobo_dsl.sim.course import Course, Train

CAT_OBSTACLE = 0b01
CAT_TRAIN = 0b10
N_CARS = 4  # the train as 4 rigid cars so it follows the curves of its track
ALL = pymunk.ShapeFilter()
OBSTACLES = pymunk.ShapeFilter(mask=CAT_OBSTACLE)  # what a ray sees when no car is near it


class TrainState:
    """Where the train is: arc length ``p`` along its track, advancing at ``speed``."""

    def __init__(self, train: Train, speed_mm_s: float, phase_mm: float) -> None:
        self.train = train
        self.speed = speed_mm_s
        self.phase = phase_mm
        self.track = train.track
        self.n = len(train.track)
        self.step_mm = train.perimeter_mm / self.n
        # per track segment i → i + 1: its start, its extent and its angle (rad)
        ends = list(zip(self.track, self.track[1:] + self.track[:1]))
        self._segments = [(x0, y0, x1 - x0, y1 - y0, math.atan2(y1 - y0, x1 - x0))
                          for (x0, y0), (x1, y1) in ends]

    def head_mm(self, t_s: float) -> float:
        return (self.phase + self.speed * t_s) % (self.n * self.step_mm)

    def pose_at(self, p_mm: float) -> tuple[float, float, float]:
        """Point and tangent angle (rad) at arc length ``p_mm`` on the track."""
        q = p_mm / self.step_mm
        x0, y0, dx, dy, angle = self._segments[int(q) % self.n]
        f = q - math.floor(q)
        return x0 + dx * f, y0 + dy * f, angle


class World:
    """pymunk space with the course's obstacles and train, and the robot's footprint."""

    def __init__(self, course: Course, footprint: tuple[float, float, float],
                 train: TrainState | None) -> None:
        rear, front, width = footprint
        self.space = pymunk.Space()
        self.obstacle_of: dict[pymunk.Shape, str] = {}
        static = self.space.static_body
        for obs in course.all_obstacles():
            shape = pymunk.Poly(static, list(obs.polygon))
            shape.filter = pymunk.ShapeFilter(categories=CAT_OBSTACLE)
            self.space.add(shape)
            self.obstacle_of[shape] = obs.name
        self.train = train
        self.cars: list[pymunk.Body] = []
        self.car_shapes: set[pymunk.Shape] = set()
        if train is not None:
            car_len = train.train.length_mm / N_CARS
            for _ in range(N_CARS):
                body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
                shape = pymunk.Poly.create_box(body, (car_len * 0.95, train.train.width_mm))
                shape.filter = pymunk.ShapeFilter(categories=CAT_TRAIN)
                self.space.add(body, shape)
                self.cars.append(body)
                self.car_shapes.add(shape)
            self.car_len = car_len
            # a car's centre farther than this from the rear axle cannot touch the robot:
            # the footprint's and the car's bounding circles, plus 1 mm
            # the fastest any point of the train moves (mm/s): the cars are interpolated
            # along segments that may be a little longer than their share of the perimeter
            self._car_speed = abs(train.speed) * max(math.hypot(dx, dy) for _x, _y, dx, dy, _a
                                                     in train._segments) / train.step_mm * 1.001 + 1.0
            self._car_radius2 = (math.hypot(car_len * 0.95 / 2, train.train.width_mm / 2) + 1.0) ** 2
            self._car_reach2 = (max(math.hypot(rear, width / 2), math.hypot(front, width / 2))
                                + math.hypot(car_len * 0.95 / 2, train.train.width_mm / 2) + 1.0) ** 2
        self.robot = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        # footprint box centred (front - rear) / 2 ahead of the rear axle
        length = rear + front
        cx = (front - rear) / 2
        self.robot_shape = pymunk.Poly(self.robot, [(cx - length / 2, -width / 2), (cx + length / 2, -width / 2),
                                                    (cx + length / 2, width / 2), (cx - length / 2, width / 2)])
        self._train_t = -1.0
        # (t, x, y, room): at time t the robot at (x, y) was this much farther than
        # train_near's reach from the train's middle (room <= 0: no such time yet)
        self._far = (0.0, 0.0, 0.0, 0.0)
        self._poses_t = -1.0
        self._poses: list[tuple[float, float, float]] = []
        # the obstacles' centres (vertex means) and the largest bounding circle (farthest
        # vertex + 1 mm, squared): a ray near none of them cannot hit one (it is not cast)
        self._obstacle_centres: list[tuple[float, float, float]] = []
        self._obstacle_radius2 = 0.0
        for obs in course.all_obstacles():
            mx = sum(px for px, _ in obs.polygon) / len(obs.polygon)
            my = sum(py for _, py in obs.polygon) / len(obs.polygon)
            r = max(math.hypot(px - mx, py - my) for px, py in obs.polygon) + 1.0
            self._obstacle_centres.append((mx, my, 0.0))
            self._obstacle_radius2 = max(self._obstacle_radius2, r * r)

    def car_poses(self, t_s: float) -> list[tuple[float, float, float]]:
        """Centre and angle (rad) of each car at ``t_s`` (computed once per time)."""
        if t_s != self._poses_t and self.train is not None:
            head = self.train.head_mm(t_s)
            self._poses = [self.train.pose_at(head - (k + 0.5) * self.car_len) for k in range(N_CARS)]
            self._poses_t = t_s
        return self._poses

    def place_train(self, t_s: float) -> None:
        """Move the train's cars to where the train is at ``t_s`` (idempotent per time)."""
        if self.train is None or t_s == self._train_t:
            return
        self._train_t = t_s
        for body, (x, y, a) in zip(self.cars, self.car_poses(t_s)):
            body.position = (x, y)
            body.angle = a
        for body in self.cars:
            self.space.reindex_shapes_for_body(body)

    def train_near(self, t_s: float, x: float, y: float) -> bool:
        """Could a car of the train touch a robot whose rear axle is at (x, y)? Cheap and
        conservative: the whole train's circle first, then each car's."""
        if self.train is None:
            return False
        t0, x0, y0, room = self._far
        if room > 0.0:  # far at t0: still far while the robot and the cars cannot close the gap
            moved = math.hypot(x - x0, y - y0) + self._car_speed * abs(t_s - t0)
            if moved < room:
                return False
        hx, hy, _ = self.train.pose_at(self.train.head_mm(t_s) - 0.5 * self.train.train.length_mm)
        reach = 0.5 * self.train.train.length_mm + 320.0  # half the train + the robot's reach
        if (hx - x) * (hx - x) + (hy - y) * (hy - y) >= reach * reach:
            self._far = (t_s, x, y, math.sqrt((hx - x) * (hx - x) + (hy - y) * (hy - y)) - reach - 1.0)
            return False
        r2 = self._car_reach2
        return any((cx - x) * (cx - x) + (cy - y) * (cy - y) < r2 for cx, cy, _ in self.car_poses(t_s))

    def contacts(self, x: float, y: float, heading_rad: float, train_near: bool = True) -> tuple[list[str], bool]:
        """Obstacles touched and whether the train is touched by the footprint at this pose.
        ``train_near=False`` (the caller knows no car can touch, see :meth:`train_near`)
        ignores the cars, wherever they were last placed."""
        self.robot.position = (x, y)
        self.robot.angle = heading_rad
        hits = self.space.shape_query(self.robot_shape)
        names = []
        train = False
        for h in hits:
            if h.shape in self.car_shapes:
                train = train_near
            else:
                name = self.obstacle_of.get(h.shape)
                if name is not None:
                    names.append(name)
        return names, train

    def sonar_mm(self, x: float, y: float, heading_rad: float, cone_deg: float, reach_mm: float,
                 t_s: float | None = None) -> float:
        """Distance to the nearest echo within the beam (three rays: centre and both cone
        edges), ``inf`` when nothing is within ``reach_mm``. With ``t_s``, the train is
        where it is at ``t_s`` (placed only when a ray passes near a car; a ray that
        passes no car ignores the cars); without, where it was last placed. A ray that passes
        near no obstacle and no car is not cast."""
        best = math.inf
        for off in (0.0, -cone_deg, cone_deg):
            a = heading_rad + math.radians(off)
            bx, by = x + reach_mm * math.cos(a), y + reach_mm * math.sin(a)
            which = ALL if self.train is not None else OBSTACLES
            if t_s is not None and self.train is not None and t_s != self._train_t:
                if self._ray_near_car(t_s, x, y, bx, by):
                    self.place_train(t_s)
                else:
                    which = OBSTACLES
            if which is OBSTACLES and not _ray_near(self._obstacle_centres, self._obstacle_radius2,
                                                    x, y, bx, by):
                continue  # no car and no obstacle near this ray: nothing to hit
            hit = self.space.segment_query_first((x, y), (bx, by), 0.0, which)
            if hit is not None and hit.alpha * reach_mm < best:
                best = hit.alpha * reach_mm
        return best

    def _ray_near_car(self, t_s: float, ax: float, ay: float, bx: float, by: float) -> bool:
        """Could the segment A→B meet a car at ``t_s``? (each car's bounding circle + 1 mm)"""
        return _ray_near(self.car_poses(t_s), self._car_radius2, ax, ay, bx, by)

    def step(self, dt: float) -> None:
        """The bare pymunk step (kinematic bodies only; kept for the benchmark and callbacks)."""
        self.space.step(dt)


def _ray_near(points: list[tuple[float, float, float]], r2: float, ax: float, ay: float,
              bx: float, by: float) -> bool:
    """Does the segment A→B pass closer than sqrt(``r2``) to one of ``points`` (x, y, any)?"""
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    for cx, cy, _ in points:
        u = ((cx - ax) * dx + (cy - ay) * dy) / dd if dd > 0.0 else 0.0
        u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
        ex, ey = ax + u * dx - cx, ay + u * dy - cy
        if ex * ex + ey * ey < r2:
            return True
    return False
