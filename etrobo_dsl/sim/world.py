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


class TrainState:
    """Where the train is: arc length ``p`` along its track, advancing at ``speed``."""

    def __init__(self, train: Train, speed_mm_s: float, phase_mm: float) -> None:
        self.train = train
        self.speed = speed_mm_s
        self.phase = phase_mm
        self.track = train.track
        self.n = len(train.track)
        self.step_mm = train.perimeter_mm / self.n

    def head_mm(self, t_s: float) -> float:
        return (self.phase + self.speed * t_s) % (self.n * self.step_mm)

    def pose_at(self, p_mm: float) -> tuple[float, float, float]:
        """Point and tangent angle (rad) at arc length ``p_mm`` on the track."""
        i = int(p_mm / self.step_mm) % self.n
        j = (i + 1) % self.n
        (x0, y0), (x1, y1) = self.track[i], self.track[j]
        f = (p_mm / self.step_mm) - math.floor(p_mm / self.step_mm)
        return x0 + (x1 - x0) * f, y0 + (y1 - y0) * f, math.atan2(y1 - y0, x1 - x0)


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
        self.robot = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        # footprint box centred (front - rear) / 2 ahead of the rear axle
        length = rear + front
        cx = (front - rear) / 2
        self.robot_shape = pymunk.Poly(self.robot, [(cx - length / 2, -width / 2), (cx + length / 2, -width / 2),
                                                    (cx + length / 2, width / 2), (cx - length / 2, width / 2)])
        self._train_t = -1.0

    def place_train(self, t_s: float) -> None:
        """Move the train's cars to where the train is at ``t_s`` (idempotent per time)."""
        if self.train is None or t_s == self._train_t:
            return
        self._train_t = t_s
        head = self.train.head_mm(t_s)
        for k, body in enumerate(self.cars):
            x, y, a = self.train.pose_at(head - (k + 0.5) * self.car_len)
            body.position = (x, y)
            body.angle = a
        for body in self.cars:
            self.space.reindex_shapes_for_body(body)

    def train_near(self, t_s: float, x: float, y: float) -> bool:
        """Could the train touch a robot whose rear axle is at (x, y)? (cheap pre-check)"""
        if self.train is None:
            return False
        hx, hy, _ = self.train.pose_at(self.train.head_mm(t_s) - 0.5 * self.train.train.length_mm)
        reach = 0.5 * self.train.train.length_mm + 320.0  # half the train + the robot's reach
        return (hx - x) * (hx - x) + (hy - y) * (hy - y) < reach * reach

    def contacts(self, x: float, y: float, heading_rad: float) -> tuple[list[str], bool]:
        """Obstacles touched and whether the train is touched by the footprint at this pose."""
        self.robot.position = (x, y)
        self.robot.angle = heading_rad
        hits = self.space.shape_query(self.robot_shape)
        names = []
        train = False
        for h in hits:
            if h.shape in self.car_shapes:
                train = True
            else:
                name = self.obstacle_of.get(h.shape)
                if name is not None:
                    names.append(name)
        return names, train

    def sonar_mm(self, x: float, y: float, heading_rad: float, cone_deg: float, reach_mm: float) -> float:
        """Distance to the nearest echo within the beam (three rays: centre and both cone
        edges), ``inf`` when nothing is within ``reach_mm``."""
        best = math.inf
        for off in (0.0, -cone_deg, cone_deg):
            a = heading_rad + math.radians(off)
            hit = self.space.segment_query_first((x, y), (x + reach_mm * math.cos(a), y + reach_mm * math.sin(a)),
                                                 0.0, pymunk.ShapeFilter())
            if hit is not None and hit.alpha * reach_mm < best:
                best = hit.alpha * reach_mm
        return best

    def step(self, dt: float) -> None:
        """The bare pymunk step (kinematic bodies only; kept for the benchmark and callbacks)."""
        self.space.step(dt)
