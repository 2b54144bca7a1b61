// HiDEM on YADE: compiled engines of the model (beam law with pair damping and the HiDEM breakage rule,
// Hertz-Mindlin with the damping of broken pairs, buoyancy, zoned drag, HiDEM's bed spring).
//
// Copyright (C) the HiDEM on YADE authors.
// This program is free software; you can redistribute it and/or modify it under the terms of the GNU General
// Public License as published by the Free Software Foundation; either version 2 of the License, or (at your
// option) any later version. It is built against YADE 2023.02a (GPL-2.0-or-later); the YADE headers it needs
// are vendored, unmodified, in ../vendor.
#pragma once

#include <lib/base/openmp-accu.hpp>
#include <core/PartialEngine.hpp>
#include <core/Scene.hpp>
#include <pkg/dem/CohesiveFrictionalContactLaw.hpp>
#include <pkg/dem/HertzMindlin.hpp>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_set>
#include <vector>

namespace yade {

/*********************************************************************************************************************
 * Beam bonds: the cohesive moment law plus the HiDEM breakage rule and the pair damping, in the loop's own pass
 *********************************************************************************************************************/
class Law2_ScGeom6D_CohFrictPhys_HidemBeam : public Law2_ScGeom6D_CohFrictPhys_CohesionMoment {
public:
	enum { FORM_RELATIVE_VELOCITY = 0, FORM_BOND_RATE = 1 };
	enum { RULE_SEED = 0, RULE_HIDEM_V2 = 1 };
	enum { MEASURE_ANGLE = 0, MEASURE_MAX_COMPONENT = 1 };
	enum { CAUSE_RULE = 0, CAUSE_TENSION = 1, CAUSE_SHEAR = 2 };

	struct Record {
		Body::id_t id1, id2;
		Real       time;
		Real       ratio; // (eps + w rot) / eps_c when it broke (NaN when YADE's own tension/shear limit broke it)
		int        cause;
	};
	// per-thread scratch (one cache line apart): written only by its own thread inside the loop
	struct alignas(64) ThreadBuffer {
		std::vector<Record> records;
		Real                maxRatio = 0;
	};

	bool go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) override;

	// --- shared with Law2_ScGeom_MindlinPhys_HidemMindlin (thread-safe as documented in the .cpp)
	void syncStep(const Scene* sc);                              // merge last step's buffers once per step (first caller)
	bool isBrokenPair(Body::id_t a, Body::id_t b) const;         // read-only during the loop
	Real applyPairDamping(Scene* sc, Interaction* I, const State* s1, const State* s2) const; // returns dissipated power (W)
	int  form() const { return formIx; }
	// HiDEM v2.1.1's pair force (glas.f90, FindCollisions) at centre distance r [m] along the unit normal n (1 -> 2),
	// added to both bodies; returns 0 beyond the attraction band (the pair may go), 1 in contact (r < contactRange),
	// 2 in the attraction band
	int hidemPairForce(Scene* sc, Interaction* I, Real r, const Vector3r& n) const;

	// --- Python
	boost::python::list  drainBroken(bool full);
	boost::python::tuple bondLoad(Body::id_t id1, Body::id_t id2);
	bool                 isBroken_py(Body::id_t id1, Body::id_t id2);
	long                 pendingCount() const;
	void                 postLoad(Law2_ScGeom6D_CohFrictPhys_HidemBeam&);

	static uint64_t pairKey(Body::id_t a, Body::id_t b)
	{
		if (a > b) std::swap(a, b);
		return (uint64_t(uint32_t(a)) << 32) | uint64_t(uint32_t(b));
	}

private:
	int formIx    = FORM_RELATIVE_VELOCITY;
	int ruleIx    = RULE_SEED;
	int measureIx = MEASURE_ANGLE;

	std::vector<ThreadBuffer>    buffers;   // sized in syncStep / ctor (single-threaded points)
	std::vector<Record>          overflow;  // records of a thread beyond buffers.size() (guarded by overflowMutex)
	std::mutex                   overflowMutex;
	std::unordered_set<uint64_t> brokenSet; // every pair in brokenPairs
	std::atomic<long>            syncedIter { -1 };
	std::mutex                   syncMutex;

	void mergeBuffers();          // single-threaded: buffers -> brokenPairs, brokenSet, log
	void rebuildSet();            // brokenPairs -> brokenSet
	void record(const Record& r); // inside the loop (own thread's buffer)
	void parseModes();            // strings -> enums (throws on an unknown name)
	Real rotationSinceBonding(const ScGeom6D* geom, const State* s1, const State* s2) const;
	bool leanGo(ScGeom6D* geom, CohFrictPhys* phys, Interaction* I, const State* s1, const State* s2);

public:
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(Law2_ScGeom6D_CohFrictPhys_HidemBeam,Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
		"HiDEM beam bond (HiDEM on YADE): the cohesive moment law of :yref:`Law2_ScGeom6D_CohFrictPhys_CohesionMoment` (used in its place in the InteractionLoop) plus, evaluated in the loop's own pass while the pair is in cache,\n\n"
		"* the HiDEM breakage rule (seed eq. S2) when :yref:`fracture<Law2_ScGeom6D_CohFrictPhys_HidemBeam.fracture>` is on, BEFORE the bond's forces: the bond breaks when eps + w rot >= eps_c, eps = (|x2 - x1| - L0)/L0 with L0 = radius1 + radius2 - unp the centre distance at bonding, rot the relative rotation since bonding (rotationMeasure), w = bendingWeight (rule 'seed') or bendingWeight x 1 m / L0 (rule 'hidem_v2'). A broken bond returns false (YADE erases the interaction, as its fragile cohesion does), is recorded (drainBroken) and joins brokenPairs; bonds YADE's own tension or shear limit breaks are recorded too.\n"
		"* the pair damping of seed eq. S1 as a force and torque every step, on the velocities the bodies have in the loop (the half-step velocities), form 'relative_velocity': F1 = -C'(v1 - v2), T1 = -C'_rot(w1 - w2) and the opposite on body 2; form 'bond_rate': the midpoint velocity vc = (v2 - v1) - (l/2)(w1 + w2) x n pulls body 1 with C' vc and body 2 with -C' vc, each with the torque (l/2) n x C' vc, and the relative spin is damped with C'_rot (T1 = C'_rot (w2 - w1), T2 = -T1).\n\n"
		"Use :yref:`Law2_ScGeom_MindlinPhys_HidemMindlin` with beam = this law to damp the Hertz-Mindlin contacts of broken pairs that still touch.",
		((bool,lean,true,,"Use the lean spring code (linear stretch, shear, bending and twist springs with the fragile tension and shear limits: the stock law's formulas without its creep, plasticity and incremental branches; the torques of each body added once) instead of calling the stock law; measured 4-11 % faster per step on a bonded block, same forces to round-off. Bonds outside the model's envelope (non-fragile, creep, incremental form, moment plasticity: maxRollPl or maxTwistPl >= 0) always use the stock code. False: the stock law, bit for bit."))
		((bool,damping,false,,"Apply the pair damping (seed eq. S1) to every bond evaluated by this law (and, through :yref:`Law2_ScGeom_MindlinPhys_HidemMindlin`, to contacts of broken pairs)."))
		((std::string,dampingForm,"relative_velocity",Attr::triggerPostLoad,"Pair damping form: 'relative_velocity' (seed eq. S1 and HiDEM) or 'bond_rate' (only the deformation rate of the pair; no force on rigid motion)."))
		((Real,cPair,0,,"Pair damping coefficient C' [kg/s] (translation), e.g. 2 ratio sqrt(kn m / 2)."))
		((Real,cRot,0,,"Rotational pair damping coefficient C'_rot [N m s/rad], e.g. 2 ratio sqrt(kr I / 2)."))
		((OpenMPAccumulator<Real>,dissipated,,,"Energy taken out by the pair damping of bonds [J]: the sum over steps and pairs of the dissipated power times dt (C'|dv|^2 + C'_rot|dw|^2 for 'relative_velocity', C'|vc|^2 + C'_rot|w2 - w1|^2 for 'bond_rate'). Writable (e.g. 0 to reset)."))
		((bool,fracture,false,,"Evaluate the breakage rule (before that, only YADE's own tension/shear limits of the bond can break it)."))
		((Real,strainThreshold,3e-4,,"Critical load eps_c of the breakage rule [1] (strain)."))
		((Real,bendingWeight,0.05,,"Weight w of the relative rotation in the breakage rule: [1/rad] (strain per radian) for rule 'seed', [m/rad] for rule 'hidem_v2' (divided by L0 in m)."))
		((std::string,rule,"seed",Attr::triggerPostLoad,"Breakage rule: 'seed' (eps + w rot >= eps_c) or 'hidem_v2' (HiDEM v2.1.1: eps + (w x 1 m / L0) rot >= eps_c)."))
		((std::string,rotationMeasure,"angle",Attr::triggerPostLoad,"Relative rotation since bonding: 'angle' (angle of the relative rotation conj(R1) R2, frame-invariant) or 'max_component' (largest |component| of rotation_vector(R1) - rotation_vector(R2), global frame; HiDEM's MAXV), R = q conj(q at bonding)."))
		((Real,maxLoadRatio,0,,"Largest (eps + w rot)/eps_c of any bond evaluated while fracture was on [1], merged at the start of each step (and by drainBroken); writable (0 to reset)."))
		((std::vector<Vector2i>,brokenPairs,,Attr::triggerPostLoad,"Pairs (id1, id2) of every bond recorded broken (by the rule or by YADE's own limits), merged at the start of the step after the break (so a bond broken at step n is a damped contact from step n+1). Writable: add pairs cut before the run to damp their contacts."))
		((bool,hidemContact,false,,"HiDEM v2.1.1's contact law on the bonds too (glas.f90, FindCollisions: every pair, bonded or not): with the centre distance r, a repulsion contactStiffness (contactRange - r)^1.5 for r < contactRange, on top of the beam, with a second dose of the pair damping when damping is on; an attraction attractionStiffness (contactRange - r) (< 0: towards each other) for contactRange < r < contactRange + attractionRange. The unbonded pairs get the same from Law2_ScGeom_FrictPhys_HidemContact, which reads these attributes."))
		((Real,contactRange,0,,"HiDEM's contact distance LNN [m] (1.1225 Scale)."))
		((Real,contactStiffness,0,,"HiDEM's repulsion coefficient EFC = Scale x Youngs Modulus [N m^-1.5]: F = EFC (LNN - r)^1.5."))
		((Real,attractionStiffness,0,,"HiDEM's attraction coefficient Scale^2 x Viscous Force [N/m]: F = Scale^2 ViscForce (LNN - r)."))
		((Real,attractionRange,0,,"Width of HiDEM's attraction band above LNN [m] (Viscous Distance x Scale); 0: no attraction."))
		((std::vector<Vector2i>,logPairs,,Attr::hidden,"Broken bonds not yet drained (ids)."))
		((std::vector<Vector3r>,logData,,Attr::hidden,"Broken bonds not yet drained (time [s], load ratio [1], cause)."))
		,
		/* init */
		,
		/* ctor */
		buffers.resize(std::max(1, omp_get_max_threads()));
		,
		/* py */
		.def("drainBroken",&Law2_ScGeom6D_CohFrictPhys_HidemBeam::drainBroken,(boost::python::arg("full")=false),"Return and forget the bonds broken since the last call: a list of (id1, id2, t) (t [s] the time of the step that broke it), or with full=True of (id1, id2, t, ratio, cause), ratio = (eps + w rot)/eps_c at breakage (NaN for YADE's own limits), cause 'rule', 'tension' (YADE's normalAdhesion) or 'shear' (YADE's shear cohesion; the pair stays a frictional contact). Call it between steps (from a PyRunner, or with the simulation stopped), never while O.run() runs in another thread.")
		.def("bondLoad",&Law2_ScGeom6D_CohFrictPhys_HidemBeam::bondLoad,(boost::python::arg("id1"),boost::python::arg("id2")),"(eps, rot, load) of the existing bond id1-id2 as the breakage rule evaluates it now (strain [1], relative rotation [rad], eps + w rot [1]).")
		.def("isBroken",&Law2_ScGeom6D_CohFrictPhys_HidemBeam::isBroken_py,(boost::python::arg("id1"),boost::python::arg("id2")),"Whether the pair is in brokenPairs (or broke in the last step and is waiting to be merged).")
		.def("pendingCount",&Law2_ScGeom6D_CohFrictPhys_HidemBeam::pendingCount,"Number of broken bonds not yet drained.")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Law2_ScGeom6D_CohFrictPhys_HidemBeam);

/*********************************************************************************************************************
 * Hertz-Mindlin contacts, with the pair damping of pairs that were bonds
 *********************************************************************************************************************/
class Law2_ScGeom_MindlinPhys_HidemMindlin : public Law2_ScGeom_MindlinPhys_Mindlin {
public:
	bool go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(Law2_ScGeom_MindlinPhys_HidemMindlin,Law2_ScGeom_MindlinPhys_Mindlin,
		"Hertz-Mindlin contact law (:yref:`Law2_ScGeom_MindlinPhys_Mindlin`, used in its place) that also applies the pair damping of :yref:`beam<Law2_ScGeom_MindlinPhys_HidemMindlin.beam>` (same form and coefficients) to the contacts of pairs in beam.brokenPairs: the broken bonds whose particles still touch (HiDEM damps them too).",
		((shared_ptr<Law2_ScGeom6D_CohFrictPhys_HidemBeam>,beam,,,"The beam law whose broken pairs, damping switch, form and coefficients are used (None: plain Hertz-Mindlin)."))
		((OpenMPAccumulator<Real>,dissipated,,,"Energy taken out by the pair damping of broken pairs in contact [J] (same definition as the beam law's). Writable."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Law2_ScGeom_MindlinPhys_HidemMindlin);

/*********************************************************************************************************************
 * HiDEM v2.1.1's contact law between unbonded particles (glas.f90, FindCollisions)
 *********************************************************************************************************************/
class Law2_ScGeom_FrictPhys_HidemContact : public LawFunctor {
public:
	bool go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) override;
	FUNCTOR2D(ScGeom, FrictPhys);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(Law2_ScGeom_FrictPhys_HidemContact,LawFunctor,
		"HiDEM v2.1.1's contact law (glas.f90, FindCollisions) for pairs without an intact bond (HiDEM on YADE; use it with Ip2_FrictMat_FrictMat_FrictPhys, whose stiffnesses it ignores): with the centre distance r and the coefficients of :yref:`beam<Law2_ScGeom_FrictPhys_HidemContact.beam>` (contactRange LNN, contactStiffness EFC, attractionStiffness, attractionRange), a repulsion EFC (LNN - r)^1.5 along the line of centres for r < LNN, damped by the beam's pair damping (same switch, form and coefficients; HiDEM's FXF pairs), and an undamped attraction attractionStiffness (LNN - r) for LNN < r < LNN + attractionRange; beyond that the interaction is erased. No tangential force (HiDEM has none). Bonded pairs get the same from the beam law (hidemContact).",
		((shared_ptr<Law2_ScGeom6D_CohFrictPhys_HidemBeam>,beam,,,"The beam law whose HiDEM contact coefficients and pair damping are used (required)."))
		((OpenMPAccumulator<Real>,dissipated,,,"Energy taken out by the pair damping of the contacts [J] (same definition as the beam law's). Writable."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Law2_ScGeom_FrictPhys_HidemContact);

/*********************************************************************************************************************
 * Bed raster: bed height and bed friction on a regular grid (bilinear, clamped at the edges)
 *********************************************************************************************************************/
class HidemBedGrid : public Serializable {
public:
	Real bedMax = 0; // largest bed height (computed in postLoad)
	Real nzMin  = 1; // smallest vertical component of the bed normal over the cells (computed in postLoad)
	Real bedHeight(Real x, Real y) const;
	Vector3r bedNormal(Real x, Real y) const;
	Real frictionAt(Real x, Real y) const;
	Real bilinear(const std::vector<Real>& v, Real x, Real y) const;
	void postLoad(HidemBedGrid&);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(HidemBedGrid,Serializable,
		"Bed height and bed friction of HiDEM on YADE on a regular x-y grid: node (i, j) at (x0 + i dx, y0 + j dy), values stored row by row, index j nx + i (numpy: values.ravel() of the (ny, nx) array). Queries are bilinear and clamped to the edge values, exactly as glacier_setup's bilinear: fx = clip((x - x0)/dx, 0, nx - 1), i = min(floor(fx), nx - 2), t = fx - i, ...; pass dx = x[1] - x[0] and x0 = x[0] of the grid's node coordinates for bit-identical results.",
		((Real,x0,0,Attr::triggerPostLoad,"x of the first node [m]."))
		((Real,dx,1,Attr::triggerPostLoad,"Node spacing in x [m] (x[1] - x[0])."))
		((int,nx,0,Attr::triggerPostLoad,"Number of nodes in x (>= 2 when a field is given)."))
		((Real,y0,0,Attr::triggerPostLoad,"y of the first node [m]."))
		((Real,dy,1,Attr::triggerPostLoad,"Node spacing in y [m] (y[1] - y[0])."))
		((int,ny,0,Attr::triggerPostLoad,"Number of nodes in y (>= 2 when a field is given)."))
		((std::vector<Real>,bed,,Attr::triggerPostLoad,"Bed height [m] at the nodes (ny x nx values, row j = y index), or empty for a flat bed at bedZ."))
		((std::vector<Real>,friction,,Attr::triggerPostLoad,"Bed friction (slipperiness) [Pa s/m] at the nodes (ny x nx values), or empty for frictionValue everywhere."))
		((Real,bedZ,0,Attr::triggerPostLoad,"Height of the flat bed [m] (used when bed is empty)."))
		((Real,frictionValue,0,,"Uniform bed friction [Pa s/m] (used when friction is empty)."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
		.def("bedHeight",&HidemBedGrid::bedHeight,(boost::python::arg("x"),boost::python::arg("y")),"Bed height [m] at (x, y).")
		.def("frictionAt",&HidemBedGrid::frictionAt,(boost::python::arg("x"),boost::python::arg("y")),"Bed friction [Pa s/m] at (x, y).")
		.def("bedNormal",&HidemBedGrid::bedNormal,(boost::python::arg("x"),boost::python::arg("y")),"Upward unit normal [1] of the bilinear bed at (x, y): (-dB/dx, -dB/dy, 1)/norm inside the grid (HiDEM v2.1.1 utils.f90 BIPINTN), (0, 0, 1) outside it and for a flat bed (HiDEM's outside its raster).")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(HidemBedGrid);

/*********************************************************************************************************************
 * Buoyancy: f m g rho_w/rho_i upwards, f the submerged fraction
 *********************************************************************************************************************/
class HidemBuoyancy : public PartialEngine {
	int profileIx = 0; // 0 layer, 1 step
public:
	void action() override;
	Real fraction(Real z) const;
	void postLoad(HidemBuoyancy&);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(HidemBuoyancy,PartialEngine,
		"Buoyancy of HiDEM on YADE (seed eq. S1, F_b), every step, on the bodies in ids (place it before NewtonIntegrator): the upward force f m g rho_w/rho_i with m the body's mass and f its submerged fraction, profile 'layer': f = clip((seaLevel - (z - h/2))/h, 0, 1) (each particle a horizontal slab of height h = layerSpacing centred on it), profile 'step' (HiDEM v2.1.1): f = 1 where z < seaLevel, else 0. Fully submerged, the net vertical force with gravity -m g is (rho_w - rho_i) g m/rho_i.",
		((Real,seaLevel,0,,"Sea level [m]."))
		((Real,layerSpacing,1,,"Layer spacing h of the 'layer' profile [m] (sqrt(2/3) d for hcp)."))
		((std::string,profile,"layer",Attr::triggerPostLoad,"Submerged fraction: 'layer' or 'step'."))
		((Real,rhoWater,1030,,"Density of the water rho_w [kg/m^3]."))
		((Real,rhoIce,917,,"Density of the ice rho_i [kg/m^3] (the density the particles' masses are made of)."))
		((Real,g,9.81,,"Gravitational acceleration [m/s^2] (magnitude; the force points along +z)."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
		.def("fraction",&HidemBuoyancy::fraction,(boost::python::arg("z")),"Submerged fraction [1] of a body at height z [m].")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(HidemBuoyancy);

/*********************************************************************************************************************
 * Zoned linear drag on absolute velocity
 *********************************************************************************************************************/
class HidemZonedDrag : public PartialEngine {
	std::vector<char> skip; // immobile ids, as a mask (built at the first step after a change)
	size_t            skipSig = size_t(-1);
public:
	void action() override;
	Real coefficient(Real x, Real y, Real z) const;
	Real coefficientAt(Real x, Real y, Real z) const
	{
		if (hasBed && !grid) throw std::invalid_argument("HidemZonedDrag.coefficient: hasBed but no grid");
		return coefficient(x, y, z);
	}
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(HidemZonedDrag,PartialEngine,
		"Position-zoned linear drag of HiDEM on YADE (seed eq. S1, C; glacier_setup.physics.DragProfile), every step, on the bodies in ids (place it before NewtonIntegrator): F = -C v on the absolute velocity and, with rotational, the torque -C w with the same C (as HiDEM). C = C_amb + s_b (C_bed - C_amb), C_amb = air + s_w (water - air), s_w = clip((seaLevel + waterlineWidth/2 - z)/waterlineWidth, 0, 1) (0 without water), s_b = clip((bedZone + bedTransition - (z - z_b(x, y)))/bedTransition, 0, 1) (0 without bed), C_bed = frictionScale friction(x, y) size^2, bed height and friction from grid. With levels > 0 the two weights are rounded to multiples of 1/levels and C_bed to the ladder (1 + 1/levels)^k, k = rint(ln C_bed / ln(1 + 1/levels)), exactly as DragProfile.quantized; levels = 0: continuous. Bodies in immobile or with x, y and z all blocked get no drag.",
		((Real,air,0,,"Drag coefficient C_air of a particle in air [kg/s] (per-m^2 value x size^2)."))
		((Real,water,0,,"Drag coefficient C_water of a particle in water [kg/s] (per-m^2 value x size^2)."))
		((Real,seaLevel,0,,"Sea level [m]."))
		((Real,waterlineWidth,1,,"Width of the linear air-water transition, centred on sea level [m]."))
		((Real,bedZone,1.5,,"Height of the bed zone above the bed (vertical distance of the centre) [m]."))
		((Real,bedTransition,1.5,,"Height of the linear transition above the bed zone [m]."))
		((bool,waterEnabled,true,,"Whether there is water (else s_w = 0)."))
		((bool,hasBed,true,,"Whether there is a bed (else s_b = 0)."))
		((Real,frictionScale,1,,"Scale of the bed friction [1]: C_bed = frictionScale x friction(x, y) x size^2."))
		((Real,size,1,,"Particle size s of the bed coefficient [m] (the diameter, or HiDEM's Scale)."))
		((int,levels,20,,"Quantisation levels (as drag.levels of the Python model); 0 for the continuous profile."))
		((bool,rotational,false,,"Also the torque -C w on the angular velocity (drag.rotational)."))
		((shared_ptr<HidemBedGrid>,grid,,,"Bed height and friction (required when hasBed)."))
		((std::vector<int>,immobile,,,"Ids that get no drag (besides bodies with x, y and z blocked)."))
		((OpenMPAccumulator<Real>,dissipated,,,"Energy taken out by the drag [J]: sum of C(|v|^2 + |w|^2 with rotational) dt. Writable."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
		.def("coefficient",&HidemZonedDrag::coefficientAt,(boost::python::arg("x"),boost::python::arg("y"),boost::python::arg("z")),"Drag coefficient C [kg/s] at a centre (x, y, z) [m].")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(HidemZonedDrag);

/*********************************************************************************************************************
 * The absorbing boundary: Lysmer-Kuhlemeyer dashpots on absolute velocity, one coefficient per axis
 *********************************************************************************************************************/
class HidemDashpot : public PartialEngine {
public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(HidemDashpot,PartialEngine,
		"Viscous (Lysmer-Kuhlemeyer 1969) boundary of HiDEM on YADE, every step, on the bodies in ids (the particles of an absorbing face; place it before NewtonIntegrator): F_i = -coefficients_i v_i for i = x, y, z on the absolute velocity, the coefficients c = Z A of the lattice's plane-wave impedance Z = sqrt(rho C) times the cross-section A each face particle stands for (glacier_setup.physics.face_dashpots). Blocked degrees of freedom get no force.",
		((Vector3r,coefficients,Vector3r::Zero(),,"Dashpot coefficients (c_x, c_y, c_z) [kg/s]."))
		((OpenMPAccumulator<Real>,dissipated,,,"Energy taken out by the dashpots [J]: sum of (c_x v_x^2 + c_y v_y^2 + c_z v_z^2) dt. Writable."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(HidemDashpot);

/*********************************************************************************************************************
 * HiDEM v2.1.1's bed: a vertical linear spring and dashpot below the onset height
 *********************************************************************************************************************/
class HidemBedSpring : public PartialEngine {
	int dirIx = 0, onsetIx = 0; // direction: 0 z, 1 normal; onset: 0 force_zero, 1 hidem_v2
public:
	void action() override;
	void postLoad(HidemBedSpring&);
	// the force on a centre at pos with velocity vel, rest distance a, bed lowered by low (returns false when off)
	bool force(const Vector3r& pos, const Vector3r& vel, Real a, Real low, Real c, Vector3r& F, Real& power) const;
	boost::python::tuple forceAt(Vector3r pos, Vector3r vel, Real mass, Real R, Real low) const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_INIT_CTOR_PY(HidemBedSpring,PartialEngine,
		"HiDEM v2.1.1's bed (wave2.f90, the bed block of the particle loop) in HiDEM on YADE, every step, on the bodies in ids (place it before NewtonIntegrator). With z_b(x, y) the bilinear bed of grid (minus lowering[id]), n = (n_x, n_y, n_z) its upward unit normal (HidemBedGrid.bedNormal), a = offset + R the rest distance (HiDEM: Scale/2) and c = 2 dampingFactor sqrt(m k) (m the body's mass; 1 is critical for one particle on its spring): direction 'z' (Bed Z Only = T): F_z = k (z_b + a - z) - c v_z; direction 'normal' (Bed Z Only = F): F = n (k (z_b + a/n_z - z) n_z - c n.v). The force acts while z < z_b + a (onset 'force_zero') or z < z_b + a/n_z (onset 'hidem_v2', HiDEM's test for both modes: with direction 'z' on a slope the band z_b + a <= z < z_b + a/n_z gets a downward force, as in HiDEM). No tangential force. Bodies with z blocked are skipped.",
		((Real,stiffness,1e8,,"Bed spring stiffness k [N/m] per particle."))
		((Real,dampingFactor,1,,"Damping factor f [1] (1 = critical)."))
		((Real,offset,0,,"Offset of the rest distance above the bed [m]: a = offset + R (HiDEM's a = Scale/2: offset = Scale/2 - R)."))
		((Real,radius,-1,,"Radius R in the rest distance [m]; <= 0: each body's sphere radius."))
		((std::string,direction,"z",Attr::triggerPostLoad,"'z' (HiDEM's Bed Z Only = T: vertical force, vertical overlap z_b + a - z) or 'normal' (Bed Z Only = F: along the bed normal, overlap (z_b + a/n_z - z) n_z)."))
		((std::string,onset,"force_zero",Attr::triggerPostLoad,"Where the spring starts: 'force_zero' (where its force is zero) or 'hidem_v2' (HiDEM v2.1.1: below z_b + a/n_z in both directions)."))
		((std::vector<Real>,lowering,,,"Per body id [m]: the bed under that body is lowered by this much (negative: raised) for its spring (a quiet start: each body starts at its spring's rest level); empty: none."))
		((shared_ptr<HidemBedGrid>,grid,,,"Bed height (required)."))
		((OpenMPAccumulator<Real>,work,,,"Energy taken out by the dashpot [J] (sum of c v_z^2 dt, or c (n.v)^2 dt, positive). Writable."))
		,
		/* init */
		,
		/* ctor */
		,
		/* py */
		.def("forceAt",&HidemBedSpring::forceAt,(boost::python::arg("pos"),boost::python::arg("vel"),boost::python::arg("mass"),boost::python::arg("R"),boost::python::arg("lowering")=0.0),"(F, on): the bed force [N] on a centre at pos [m] moving with vel [m/s], of mass [kg] and radius R [m] (for a = offset + R), the bed lowered by lowering [m], and whether the spring acts there.")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(HidemBedSpring);

} // namespace yade
