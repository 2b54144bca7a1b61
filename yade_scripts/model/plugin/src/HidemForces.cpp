// HiDEM on YADE: per-body force engines (buoyancy, zoned drag, HiDEM's bed spring) and the bed raster.
// GPL-2.0-or-later (see HidemEngines.hpp). Every engine loops over its ids with OpenMP and adds its forces with
// scene->forces.addForce/addTorque (per-thread accumulators, thread-safe); place them before NewtonIntegrator.

#include "HidemEngines.hpp"

#include <pkg/common/Sphere.hpp>

#include <cmath>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((HidemBedGrid)(HidemBuoyancy)(HidemZonedDrag)(HidemBedSpring)(HidemDashpot));

namespace {
	inline Real clip(Real v, Real lo, Real hi) { return math::max(lo, math::min(hi, v)); } // numpy.clip (no NaN)
	inline bool hasGrid(const HidemBedGrid& g, const std::vector<Real>& v) { return !v.empty() && g.nx >= 2 && g.ny >= 2; }
	void checkGrid(const HidemBedGrid* g, const char* who, bool needBed)
	{
		if (!g) throw std::runtime_error(std::string(who) + ": grid (a HidemBedGrid) is not set");
		const size_t n = size_t(std::max(0, g->nx)) * size_t(std::max(0, g->ny));
		for (const std::vector<Real>* v : { &g->bed, &g->friction }) {
			if (v->empty()) continue;
			if (g->nx < 2 || g->ny < 2 || v->size() != n)
				throw std::runtime_error(
				        std::string(who) + ": HidemBedGrid fields need nx, ny >= 2 and nx*ny values (nx=" + std::to_string(g->nx)
				        + ", ny=" + std::to_string(g->ny) + ", bed " + std::to_string(g->bed.size()) + ", friction "
				        + std::to_string(g->friction.size()) + " values)");
		}
		if (g->dx == 0 || g->dy == 0) throw std::runtime_error(std::string(who) + ": HidemBedGrid dx and dy must be nonzero");
		(void)needBed;
	}
	// a bilinear value never exceeds the largest node value by more than a few ulps; keep a wide margin
	inline Real aboveMargin(Real z, Real top) { return 1e-6 * (1.0 + std::abs(z) + std::abs(top)); }
}

/*************************************************************** HidemBedGrid */

void HidemBedGrid::postLoad(HidemBedGrid&)
{
	nzMin = 1;
	if (bed.empty()) bedMax = bedZ;
	else {
		bedMax = bed[0];
		for (Real v : bed)
			bedMax = math::max(bedMax, v);
		if (hasGrid(*this, bed) && bed.size() == size_t(nx) * size_t(ny)) // the steepest point of each cell is a corner
			for (long j = 0; j + 1 < ny; j++)
				for (long i = 0; i + 1 < nx; i++)
					for (int c = 0; c < 4; c++)
						nzMin = math::min(nzMin, bedNormal(x0 + (i + (c & 1)) * dx, y0 + (j + (c >> 1)) * dy)[2]);
	}
}

Vector3r HidemBedGrid::bedNormal(Real xq, Real yq) const
{
	// HiDEM v2.1.1 utils.f90 BIPINTN: the upward unit normal of the bilinear surface on the cell holding (x, y),
	// (-dB/dx, -dB/dy, 1)/norm; outside the raster (0, 0, 1) (wave2.f90: InDomain false)
	if (!hasGrid(*this, bed)) return Vector3r(0, 0, 1);
	const Real fx = (xq - x0) / dx, fy = (yq - y0) / dy;
	if (!(fx >= 0 && fy >= 0 && fx <= nx - 1.0 && fy <= ny - 1.0)) return Vector3r(0, 0, 1);
	const long i  = std::min(long(fx), long(nx - 2));
	const long j  = std::min(long(fy), long(ny - 2));
	const Real tx = fx - Real(i), ty = fy - Real(j);
	const Real v00 = bed[size_t(j * nx + i)], v01 = bed[size_t(j * nx + i + 1)];
	const Real v10 = bed[size_t((j + 1) * nx + i)], v11 = bed[size_t((j + 1) * nx + i + 1)];
	const Real gx = ((v01 - v00) * (1 - ty) + (v11 - v10) * ty) / dx;
	const Real gy = ((v10 - v00) * (1 - tx) + (v11 - v01) * tx) / dy;
	return Vector3r(-gx, -gy, 1) / std::sqrt(gx * gx + gy * gy + 1);
}

Real HidemBedGrid::bilinear(const std::vector<Real>& v, Real xq, Real yq) const
{
	// glacier_setup.gridio.bilinear, operation for operation
	const Real fx = clip((xq - x0) / dx, 0.0, nx - 1.0);
	const Real fy = clip((yq - y0) / dy, 0.0, ny - 1.0);
	const long i  = std::min(long(fx), long(nx - 2));
	const long j  = std::min(long(fy), long(ny - 2));
	const Real tx = fx - Real(i);
	const Real ty = fy - Real(j);
	const Real v00 = v[size_t(j * nx + i)];
	const Real v01 = v[size_t(j * nx + i + 1)];
	const Real v10 = v[size_t((j + 1) * nx + i)];
	const Real v11 = v[size_t((j + 1) * nx + i + 1)];
	return v00 * (1 - tx) * (1 - ty) + v01 * tx * (1 - ty) + v10 * (1 - tx) * ty + v11 * tx * ty;
}

Real HidemBedGrid::bedHeight(Real x, Real y) const { return hasGrid(*this, bed) ? bilinear(bed, x, y) : bedZ; }

Real HidemBedGrid::frictionAt(Real x, Real y) const { return hasGrid(*this, friction) ? bilinear(friction, x, y) : frictionValue; }

/*************************************************************** HidemBuoyancy */

void HidemBuoyancy::postLoad(HidemBuoyancy&)
{
	if (profile == "layer") profileIx = 0;
	else if (profile == "step")
		profileIx = 1;
	else
		throw std::invalid_argument("HidemBuoyancy.profile must be 'layer' or 'step', not '" + profile + "'");
}

Real HidemBuoyancy::fraction(Real z) const
{
	if (profileIx == 1) return (z < seaLevel) ? 1.0 : 0.0;
	return clip((seaLevel - (z - 0.5 * layerSpacing)) / layerSpacing, 0.0, 1.0); // physics.submerged_fraction
}

void HidemBuoyancy::action()
{
	const long n = long(ids.size());
	if (profileIx == 0 && !(layerSpacing > 0)) throw std::runtime_error("HidemBuoyancy: layerSpacing must be > 0");
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static) if (n > 512)
#endif
	for (long k = 0; k < n; k++) {
		const Body::id_t        id = ids[size_t(k)];
		const shared_ptr<Body>& b  = Body::byId(id, scene);
		if (!b) continue;
		const State* st = b->state.get();
		const Real   f  = fraction(st->pos[2]);
		if (f <= 0) continue;
		scene->forces.addForce(id, Vector3r(0, 0, f * st->mass * g * rhoWater / rhoIce)); // physics.buoyancy_force
	}
}

/*************************************************************** HidemZonedDrag */

Real HidemZonedDrag::coefficient(Real x, Real y, Real z) const
{
	// glacier_setup.physics.DragProfile.fractions / coefficient / quantized
	Real sw = 0, sb = 0;
	if (waterEnabled) sw = clip((seaLevel + 0.5 * waterlineWidth - z) / waterlineWidth, 0.0, 1.0);
	if (hasBed) {
		const HidemBedGrid& gr = *grid;
		// far above the highest bed node s_b is exactly 0: skip the raster
		if (!(hasGrid(gr, gr.bed) && z - gr.bedMax > bedZone + bedTransition + aboveMargin(z, gr.bedMax))) {
			const Real dist = z - gr.bedHeight(x, y);
			sb              = clip((bedZone + bedTransition - dist) / bedTransition, 0.0, 1.0);
		}
	}
	if (levels > 0) {
		sw = std::nearbyint(sw * levels) / levels;
		sb = std::nearbyint(sb * levels) / levels;
	}
	const Real amb = air + sw * (water - air);
	if (sb == 0) return amb; // amb + 0 (C_bed - amb) == amb
	Real cb = frictionScale * grid->frictionAt(x, y) * size * size;
	if (levels > 0) {
		const Real ratio = 1.0 + 1.0 / levels;
		const Real k     = std::nearbyint(std::log(math::max(cb, Real(1e-300))) / std::log(ratio));
		cb               = (cb > 0) ? std::pow(ratio, k) : 0.0;
	}
	return amb + sb * (cb - amb);
}

void HidemZonedDrag::action()
{
	if (hasBed) checkGrid(grid.get(), "HidemZonedDrag", true);
	if (waterEnabled && !(waterlineWidth > 0)) throw std::runtime_error("HidemZonedDrag: waterlineWidth must be > 0");
	if (hasBed && !(bedTransition > 0)) throw std::runtime_error("HidemZonedDrag: bedTransition must be > 0");
	// immobile ids as a mask, rebuilt when the list changes
	size_t sig = immobile.size();
	for (int id : immobile)
		sig = sig * 1000003u + size_t(id);
	if (sig != skipSig) {
		skip.assign(scene->bodies->size(), 0);
		for (int id : immobile)
			if (id >= 0 && size_t(id) < skip.size()) skip[size_t(id)] = 1;
		skipSig = sig;
	}
	const long n  = long(ids.size());
	const Real dt = scene->dt;
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static) if (n > 512)
#endif
	for (long k = 0; k < n; k++) {
		const Body::id_t        id = ids[size_t(k)];
		const shared_ptr<Body>& b  = Body::byId(id, scene);
		if (!b) continue;
		const State* st = b->state.get();
		if ((st->blockedDOFs & State::DOF_XYZ) == State::DOF_XYZ) continue;
		if (size_t(id) < skip.size() && skip[size_t(id)]) continue;
		const Real C = coefficient(st->pos[0], st->pos[1], st->pos[2]);
		if (C == 0) continue;
		scene->forces.addForce(id, -C * st->vel);
		Real p = C * st->vel.squaredNorm();
		if (rotational) {
			scene->forces.addTorque(id, -C * st->angVel);
			p += C * st->angVel.squaredNorm();
		}
		dissipated += p * dt;
	}
}

/*************************************************************** HidemDashpot */

void HidemDashpot::action()
{
	const long n  = long(ids.size());
	const Real dt = scene->dt;
	for (long k = 0; k < n; k++) {
		const Body::id_t        id = ids[size_t(k)];
		const shared_ptr<Body>& b  = Body::byId(id, scene);
		if (!b) continue;
		const State* st = b->state.get();
		Vector3r     F  = Vector3r::Zero();
		Real         p  = 0;
		for (int i = 0; i < 3; i++) {
			if (st->blockedDOFs & State::axisDOF(i, false)) continue;
			F[i] = -coefficients[i] * st->vel[i];
			p += coefficients[i] * st->vel[i] * st->vel[i];
		}
		scene->forces.addForce(id, F);
		dissipated += p * dt;
	}
}

/*************************************************************** HidemBedSpring */

void HidemBedSpring::postLoad(HidemBedSpring&)
{
	if (direction == "z") dirIx = 0;
	else if (direction == "normal")
		dirIx = 1;
	else
		throw std::invalid_argument("HidemBedSpring.direction must be 'z' or 'normal', not '" + direction + "'");
	if (onset == "force_zero") onsetIx = 0;
	else if (onset == "hidem_v2")
		onsetIx = 1;
	else
		throw std::invalid_argument("HidemBedSpring.onset must be 'force_zero' or 'hidem_v2', not '" + onset + "'");
}

bool HidemBedSpring::force(const Vector3r& pos, const Vector3r& vel, Real a, Real low, Real c, Vector3r& F, Real& power) const
{
	// glacier_setup.physics.bed_spring_force, operation for operation
	const HidemBedGrid& gr = *grid;
	const Real          zb = gr.bedHeight(pos[0], pos[1]) - low;
	const bool          needN = dirIx == 1 || onsetIx == 1;
	const Vector3r      n     = needN ? gr.bedNormal(pos[0], pos[1]) : Vector3r(0, 0, 1);
	const Real          top   = (dirIx == 1 || onsetIx == 1) ? zb + a / n[2] : zb + a;
	if (!(pos[2] < top)) return false;
	if (dirIx == 0) {
		F     = Vector3r(0, 0, stiffness * (zb + a - pos[2]) - c * vel[2]);
		power = c * vel[2] * vel[2];
	} else {
		const Real vn = n.dot(vel);
		F             = n * (stiffness * ((zb + a / n[2] - pos[2]) * n[2]) - c * vn);
		power         = c * vn * vn;
	}
	return true;
}

boost::python::tuple HidemBedSpring::forceAt(Vector3r pos, Vector3r vel, Real mass, Real R, Real low) const
{
	checkGrid(grid.get(), "HidemBedSpring", true);
	Vector3r   F(Vector3r::Zero());
	Real       p  = 0;
	const bool on = force(pos, vel, offset + R, low, 2.0 * dampingFactor * std::sqrt(mass * stiffness), F, p);
	return boost::python::make_tuple(F, on);
}

void HidemBedSpring::action()
{
	checkGrid(grid.get(), "HidemBedSpring", true);
	const HidemBedGrid& gr     = *grid;
	const bool          raster = hasGrid(gr, gr.bed);
	const long          n      = long(ids.size());
	const Real          dt     = scene->dt;
	const Real          k      = stiffness;
	const Real          slope  = (dirIx == 1 || onsetIx == 1) ? 1.0 / gr.nzMin : 1.0; // largest a/n_z over a
	Real                raise  = 0;                                                 // largest raising of the bed
	for (Real v : lowering)
		raise = math::max(raise, -v);
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static) if (n > 512)
#endif
	for (long q = 0; q < n; q++) {
		const Body::id_t        id = ids[size_t(q)];
		const shared_ptr<Body>& b  = Body::byId(id, scene);
		if (!b) continue;
		const State* st = b->state.get();
		if (st->blockedDOFs & State::DOF_Z) continue;
		Real R = radius;
		if (!(R > 0)) {
			const Sphere* sph = dynamic_cast<const Sphere*>(b->shape.get());
			R                 = sph ? sph->radius : 0.0;
		}
		const Real a = offset + R;
		const Real z = st->pos[2];
		if (raster && z - (gr.bedMax + raise + a * slope) > aboveMargin(z, gr.bedMax)) continue; // above the highest onset
		const Real low = (size_t(id) < lowering.size()) ? lowering[size_t(id)] : 0.0;
		const Real c   = 2.0 * dampingFactor * std::sqrt(st->mass * k);
		Vector3r   F;
		Real       p;
		if (!force(st->pos, st->vel, a, low, c, F, p)) continue;
		scene->forces.addForce(id, F);
		work += p * dt;
	}
}

} // namespace yade
