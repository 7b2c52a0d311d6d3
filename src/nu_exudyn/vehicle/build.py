"""A thin layer over Exudyn's ``mbs.Create*`` calls that works in world hardpoints.

The suspension data are world coordinates of the design position (ISO 8855, origin at road level under
the front-axle centre, x forward, y left, z up). Every body is created with its reference frame at a world
point and axes parallel to the world axes, so a hardpoint's body-local position is just ``p - ref``;
this class keeps those reference points so that templates can name joints by world hardpoints only.
"""
import numpy as np
import exudyn as exu
from exudyn.utilities import RigidBodyInertia

IDENTITY = np.eye(3)


def universal_axes(joint, bushing):
    """Universal-joint axes (columns) of an arm pivoting on a joint and a bushing: the swing axis
    joint -> bushing, the locked axis, the near-vertical axis (free).

    Were the free axis not along the joint-bushing line, swinging the arm would strain the bushing and
    stiffen the wheel rate."""
    e1 = bushing - joint
    e1 = e1 / np.linalg.norm(e1)
    e3 = np.array([0.0, 0.0, 1.0]) - e1[2] * e1
    e3 /= np.linalg.norm(e3)
    return np.column_stack([e1, np.cross(e3, e1), e3])


class Builder:
    """Creates bodies, joints and force elements on ``mbs`` from world coordinates."""

    def __init__(self, mbs, gravity=(0.0, 0.0, 0.0)):
        self.mbs = mbs
        self.gravity = [float(g) for g in gravity]
        self._ref = {}
        self._names = set()
        self.total_mass_kg = 0.0
        self.ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])
        self._ref[int(self.ground)] = np.zeros(3)

    # ---- bodies ----
    def body(self, name, mass_kg, inertia_kgm2, position, node_type=None) -> int:
        """A rigid body with its CoG at ``position`` (world) and a diagonal inertia about it;
        ``node_type`` an ``exu.NodeType`` (default: Euler parameters)."""
        base, n = name, 1
        while name in self._names:      # Exudyn item names must be unique
            n += 1
            name = f"{base}_{n}"
        self._names.add(name)
        inertia = RigidBodyInertia(mass=float(mass_kg), inertiaTensor=np.diag([float(i) for i in inertia_kgm2]))
        extra = {} if node_type is None else {"nodeType": node_type}
        b = self.mbs.CreateRigidBody(name=name, inertia=inertia, referencePosition=list(map(float, position)),
                                     gravity=self.gravity, **extra)
        self._ref[int(b)] = np.array(position, float)
        self.total_mass_kg += float(mass_kg)
        return b

    def reference(self, body) -> np.ndarray:
        return self._ref[int(body)]

    def local(self, body, point) -> list:
        return [float(v) for v in np.asarray(point, float) - self._ref[int(body)]]

    def node(self, body) -> int:
        return self.mbs.GetObject(body)["nodeNumber"]

    # ---- joints ----
    def spherical(self, b0, b1, point):
        return self.mbs.CreateSphericalJoint(itemNumbers=[b0, b1], position=list(map(float, point)),
                                             useGlobalFrame=True, show=False)

    def generic(self, b0, b1, point, constrained_axes, axes=IDENTITY):
        """Constrained axes [x, y, z, rx, ry, rz] in the world frame ``axes`` (columns) at ``point``."""
        return self.mbs.CreateGenericJoint(itemNumbers=[b0, b1], position=list(map(float, point)),
                                           rotationMatrixAxes=np.asarray(axes, float),
                                           constrainedAxes=list(constrained_axes), useGlobalFrame=True,
                                           show=False)

    def prismatic(self, b0, b1, point, axis):
        return self.mbs.CreatePrismaticJoint(itemNumbers=[b0, b1], position=list(map(float, point)),
                                             axis=[float(a) for a in axis], useGlobalFrame=True, show=False)

    def revolute(self, b0, b1, point, axis):
        return self.mbs.CreateRevoluteJoint(itemNumbers=[b0, b1], position=list(map(float, point)),
                                            axis=[float(a) for a in axis], useGlobalFrame=True, show=False)

    def distance(self, b0, p0, b1, p1):
        """A massless rod with ball joints at both ends (Table A.5/A.6 'Spherical-Spherical')."""
        return self.mbs.CreateDistanceConstraint(itemNumbers=[b0, b1], localPosition0=self.local(b0, p0),
                                                 localPosition1=self.local(b1, p1), show=False)

    # ---- force elements ----
    def bushing(self, b0, b1, point, stiffness, damping):
        """6-DOF rubber bushing (Exudyn's RigidBodySpringDamper) at a world point, world-axis matrices."""
        return self.mbs.CreateRigidBodySpringDamper(
            itemNumbers=[b0, b1], localPosition0=self.local(b0, point), localPosition1=self.local(b1, point),
            stiffness=np.asarray(stiffness, float), damping=np.asarray(damping, float),
            rotationMatrixJoint=IDENTITY, useGlobalFrame=True, show=False)

    def spring_damper(self, b0, p0, b1, p1, force_function=0, stiffness=0.0, damping=0.0):
        """A spring-damper along the line p0-p1; ``force_function(deltaL, deltaL_t)`` gives the tension."""
        uf = 0
        if force_function:
            def uf(mbs, t, item, deltaL, deltaL_t, k, d, f0):
                return force_function(deltaL, deltaL_t)
        return self.mbs.CreateSpringDamper(itemNumbers=[b0, b1], localPosition0=self.local(b0, p0),
                                           localPosition1=self.local(b1, p1), stiffness=float(stiffness),
                                           damping=float(damping), springForceUserFunction=uf, show=False)

    def force(self, body, point, vector=(0.0, 0.0, 0.0)):
        """A world-direction force at a body point (the point moves with the body)."""
        return self.mbs.CreateForce(itemNumber=body, loadVector=[float(v) for v in vector],
                                    localPosition=self.local(body, point), bodyFixed=False, show=False)

    def torque(self, body, vector=(0.0, 0.0, 0.0)):
        return self.mbs.CreateTorque(itemNumber=body, loadVector=[float(v) for v in vector],
                                     bodyFixed=False, show=False)

    # ---- reading the state ----
    def position(self, body, point) -> np.ndarray:
        return np.array(self.mbs.GetObjectOutputBody(body, exu.OutputVariableType.Position,
                                                     localPosition=self.local(body, point)))

    def rotation(self, body) -> np.ndarray:
        return np.array(self.mbs.GetObjectOutputBody(body, exu.OutputVariableType.RotationMatrix,
                                                     localPosition=[0.0, 0.0, 0.0])).reshape(3, 3)
