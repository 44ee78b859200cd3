// pinarm._stepper: the plant stepped in compiled code, B rows over one control interval.
//
// The Python side (src/pinarm/simulation/compiled.py) checks every input before calling in here;
// the checks below repeat only what keeps memory safe (shapes, index ranges), so that a direct
// call with bad arrays raises instead of crashing.
//
// Models cross once: a Plants object holds a pointer to each pinocchio::Model that pin's Python
// binding owns (boost.python's lvalue extraction, no copy, no serialization: Pinocchio 4.1 cannot
// round-trip a model with mimic joints through its serialization), keeps the Python objects alive,
// and keeps one pinocchio::Data per (thread, plant) across calls.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/vector.h>

#include <boost/python.hpp>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace nb = nanobind;
namespace bp = boost::python;
using pinocchio::Data;
using pinocchio::Model;
using Vec = Eigen::VectorXd;
using Map = Eigen::Map<Vec>;
using CMap = Eigen::Map<const Vec>;

template <typename T, typename Shape = nb::any>
using Arr = nb::ndarray<T, nb::numpy, nb::c_contig, nb::device::cpu>;

namespace {

const Model* extract_model(nb::handle obj) {
  bp::object o{bp::handle<>(bp::borrowed(obj.ptr()))};
  bp::extract<const Model&> ex(o);
  if (!ex.check()) throw nb::type_error("pinarm._stepper: expected a pinocchio.Model");
  return &ex();
}

bool has_mimic(const Model& m) {
  for (std::size_t j = 1; j < m.joints.size(); ++j)
    if (m.joints[j].shortname() == "JointModelMimic") return true;
  return false;
}

struct Plant {
  const Model* model;
  bool mimic;
};

struct Stage {
  Vec q2, q3, q4, x, v2, v3, v4, k1, k2, k3, k4, tp, t;
  Eigen::MatrixXd M;
  Eigen::LLT<Eigen::MatrixXd> llt;
  void resize(int nq, int nv) {
    for (Vec* w : {&q2, &q3, &q4}) w->resize(nq);
    for (Vec* w : {&x, &v2, &v3, &v4, &k1, &k2, &k3, &k4, &tp, &t}) w->resize(nv);
    M.resize(nv, nv);
    llt = Eigen::LLT<Eigen::MatrixXd>(nv);
  }
};

void need(bool ok, const std::string& what) {
  if (!ok) throw nb::value_error(("pinarm._stepper: " + what).c_str());
}

}  // namespace

class Plants {
 public:
  Plants(std::vector<nb::object> models, int threads, bool rk4, double dt, double bound2)
      : objects_(std::move(models)), threads_(std::max(1, threads)), rk4_(rk4), dt_(dt),
        bound2_(bound2) {
    need(std::isfinite(dt) && dt > 0.0, "dt must be finite and > 0");
    need(!objects_.empty(), "no models");
    for (auto& o : objects_) {
      const Model* m = extract_model(o);
      plants_.push_back(Plant{m, has_mimic(*m)});
    }
    nq_ = plants_[0].model->nq;
    nv_ = plants_[0].model->nv;
    for (auto& p : plants_)
      need(p.model->nq == nq_ && p.model->nv == nv_, "models of different sizes");
    euclid_ = nq_ == nv_;
    // A pinocchio::Data holds no model parameter, only sizes and the tree: plants with the
    // first one's tree (every payload or mass variant of an arm) share its Data on a thread,
    // which keeps a batch of distinct plants in cache.
    for (std::size_t i = 0; i < plants_.size(); ++i)
      slot_.push_back(same_tree(*plants_[0].model, *plants_[i].model) ? 0 : i);
    datas_.resize(threads_);
    for (auto& d : datas_) d.resize(plants_.size());
    stages_.resize(threads_);
    for (auto& s : stages_) s.resize(nq_, nv_);
  }
  Plants(const Plants&) = delete;
  Plants& operator=(const Plants&) = delete;

  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int threads() const { return threads_; }
  std::size_t size() const { return plants_.size(); }
  std::vector<bool> mimic() const {
    std::vector<bool> out;
    for (auto& p : plants_) out.push_back(p.mimic);
    return out;
  }

  // The active rows (copied): each row's plant, friction (−b, −F_c, 1/v_s per joint) and the
  // joint stops; fixed until the next call (after rows are dropped).
  void configure(Arr<const int64_t> group, std::optional<Arr<const double>> fb,
                 std::optional<Arr<const double>> fc, std::optional<Arr<const double>> finv,
                 std::optional<Arr<const double>> lo, std::optional<Arr<const double>> hi,
                 std::optional<Arr<const int64_t>> v_index) {
    need(group.ndim() == 1 && group.shape(0) > 0, "group must be (b,), b >= 1");
    const std::size_t B = group.shape(0);
    for (std::size_t r = 0; r < B; ++r)
      need(group.data()[r] >= 0 && std::size_t(group.data()[r]) < plants_.size(),
           "group index out of range");
    const bool fric = fb.has_value();
    need(fc.has_value() == fric && finv.has_value() == fric,
         "friction needs viscous, coulomb and 1/v_s together");
    if (fric) {
      check2(*fb, B, nv_, "viscous");
      check2(*fc, B, nv_, "coulomb");
      check2(*finv, B, nv_, "1/v_s");
    }
    const bool stops = lo.has_value();
    need(hi.has_value() == stops && v_index.has_value() == stops,
         "stops need lower, upper and v_index together");
    if (stops) {
      need(lo->ndim() == 1 && int(lo->shape(0)) == nq_, "lower must be (nq,)");
      need(hi->ndim() == 1 && int(hi->shape(0)) == nq_, "upper must be (nq,)");
      need(v_index->ndim() == 1 && int(v_index->shape(0)) == nq_, "v_index must be (nq,)");
      for (int i = 0; i < nq_; ++i) {
        const int64_t iv = v_index->data()[i];
        const bool limited = std::isfinite(lo->data()[i]) || std::isfinite(hi->data()[i]);
        need(iv >= -1 && iv < nv_ && (iv >= 0 || !limited), "v_index out of range");
      }
    }
    group_.assign(group.data(), group.data() + B);
    auto copy = [](auto& dst, const auto& src, std::size_t size) {
      if (src) dst.assign(src->data(), src->data() + size); else dst.clear();
    };
    copy(nb_, fb, B * nv_);
    copy(nfc_, fc, B * nv_);
    copy(inv_, finv, B * nv_);
    copy(lo_, lo, std::size_t(nq_));
    copy(hi_, hi, std::size_t(nq_));
    copy(v_index_, v_index, std::size_t(nq_));
  }

  // One control interval of n samples for the configured rows (see pinarm.simulation.plant.seam).
  std::pair<int64_t, int64_t> step(
      Arr<const double> q, Arr<const double> v, Arr<const double> tau,
      std::optional<Arr<const double>> ext, int n, bool advance, Arr<double> Q, Arr<double> V,
      Arr<double> A, std::optional<Arr<double>> F, std::optional<Arr<int8_t>> hit,
      std::optional<Arr<double>> hit_v, Arr<double> q_end, Arr<double> v_end,
      Arr<int64_t> failed, int threads) {
    const std::size_t B = group_.size();
    need(B > 0, "configure() the rows first");
    need(n >= 1, "n must be >= 1");
    check2(q, B, nq_, "q");
    check2(v, B, nv_, "v");
    check2(tau, B, nv_, "tau");
    check2(q_end, B, nq_, "q_end");
    check2(v_end, B, nv_, "v_end");
    check3(Q, n, B, nq_, "Q");
    check3(V, n, B, nv_, "V");
    check3(A, n, B, nv_, "A");
    need(failed.ndim() == 1 && failed.shape(0) == B, "failed must be (b,)");
    if (ext) check3(*ext, n, B, nv_, "ext");
    const bool fric = !nb_.empty();
    need(F.has_value() == fric, "F (n, b, nv) is required exactly when the rows have friction");
    if (fric) check3(*F, n, B, nv_, "F");
    const bool stops = !lo_.empty();
    need(hit.has_value() == stops && hit_v.has_value() == stops,
         "hit and hit_v are required exactly when the rows have stops");
    if (stops) {
      check3(*hit, n, B, nq_, "hit");
      check3(*hit_v, n, B, nq_, "hit_v");
    }
    Job job;
    job.group = group_.data();
    job.q = q.data();
    job.v = v.data();
    job.tau = tau.data();
    job.ext = ext ? ext->data() : nullptr;
    job.n = n;
    job.steps = advance ? n : n - 1;
    job.rk4 = rk4_;
    job.dt = dt_;
    job.Q = Q.data();
    job.V = V.data();
    job.A = A.data();
    job.F = fric ? F->data() : nullptr;
    job.nb = fric ? nb_.data() : nullptr;
    job.nfc = fric ? nfc_.data() : nullptr;
    job.inv = fric ? inv_.data() : nullptr;
    job.lo = stops ? lo_.data() : nullptr;
    job.hi = stops ? hi_.data() : nullptr;
    job.v_index = stops ? v_index_.data() : nullptr;
    job.hit = stops ? hit->data() : nullptr;
    job.hit_v = stops ? hit_v->data() : nullptr;
    job.q_end = q_end.data();
    job.v_end = v_end.data();
    job.failed = failed.data();
    job.bound2 = bound2_;
    job.B = B;
    run(job, threads);
    int64_t n_failed = 0, n_hits = 0;
    for (std::size_t r = 0; r < B; ++r) n_failed += job.failed[r] > 0;
    if (stops)
      for (std::size_t k = 0; k < std::size_t(n) * B * nq_; ++k) n_hits += job.hit[k] != 0;
    return {n_failed, n_hits};
  }

  // Forward dynamics of one row's plant: ABA(q, v, τ) (or M⁻¹(τ − h) on a mimic model).
  void accel(int64_t plant, Arr<const double> q, Arr<const double> v, Arr<const double> tau,
             Arr<double> out, bool world) {
    need(plant >= 0 && std::size_t(plant) < plants_.size(), "plant index out of range");
    need(q.ndim() == 1 && int(q.shape(0)) == nq_, "q must be (nq,)");
    need(v.ndim() == 1 && int(v.shape(0)) == nv_, "v must be (nv,)");
    need(tau.ndim() == 1 && int(tau.shape(0)) == nv_, "tau must be (nv,)");
    need(out.ndim() == 1 && int(out.shape(0)) == nv_, "out must be (nv,)");
    const Plant& p = plants_[plant];
    Stage& s = stages_[0];
    s.tp = CMap(tau.data(), nv_);
    Map(out.data(), nv_) =
        fd(p, data(0, plant), s, CMap(q.data(), nq_), CMap(v.data(), nv_), s.tp, world);
  }

 private:
  struct Job {
    const int64_t* group;
    const double *q, *v, *tau, *ext;
    int n, steps;
    bool rk4;
    double dt;
    double *Q, *V, *A, *F;
    const double *nb, *nfc, *inv;
    const double *lo, *hi;
    const int64_t* v_index;
    int8_t* hit;
    double* hit_v;
    double *q_end, *v_end;
    int64_t* failed;
    double bound2;
    std::size_t B;
  };

  template <typename T>
  void check2(const T& a, std::size_t B, int w, const char* name) const {
    need(a.ndim() == 2 && a.shape(0) == B && int(a.shape(1)) == w,
         std::string(name) + " must be (b, " + std::to_string(w) + ")");
  }
  template <typename T>
  void check3(const T& a, int n, std::size_t B, int w, const char* name) const {
    need(a.ndim() == 3 && int(a.shape(0)) == n && a.shape(1) == B && int(a.shape(2)) == w,
         std::string(name) + " must be (n, b, " + std::to_string(w) + ")");
  }

  Data& data(int thread, std::size_t plant) {
    const std::size_t k = slot_[plant];
    auto& slot = datas_[thread][k];
    if (!slot) slot = std::make_unique<Data>(*plants_[k].model);
    return *slot;
  }

  static bool same_tree(const Model& a, const Model& b) {
    if (a.njoints != b.njoints || a.nq != b.nq || a.nv != b.nv || a.parents != b.parents)
      return false;
    for (int j = 1; j < a.njoints; ++j)
      if (a.joints[j].shortname() != b.joints[j].shortname() ||
          a.joints[j].idx_q() != b.joints[j].idx_q() || a.joints[j].idx_v() != b.joints[j].idx_v())
        return false;
    return true;
  }

  static const Vec& fd(const Plant& p, Data& d, Stage& s, const Eigen::Ref<const Vec>& q,
                       const Eigen::Ref<const Vec>& v, const Vec& tau, bool world) {
    if (!p.mimic) {
      return pinocchio::aba(*p.model, d, q, v, tau,
                            world ? pinocchio::Convention::WORLD : pinocchio::Convention::LOCAL);
    }
    // Pinocchio 4.1's ABA does not support mimic joints: M(q)⁻¹ (τ − h(q, v)) from CRBA and RNEA.
    pinocchio::crba(*p.model, d, q);
    s.t = tau - pinocchio::nonLinearEffects(*p.model, d, q, v);
    s.llt.compute(d.M.selfadjointView<Eigen::Upper>());  // M is symmetric positive definite
    d.ddq = s.llt.solve(s.t);
    return d.ddq;
  }

  void run(const Job& job, int threads) {
    const std::size_t B = job.B;
    const int nt = std::max(1, std::min({threads, threads_, int(B)}));
    nb::gil_scoped_release release;
    if (nt == 1) {
      rows(job, 0, 0, B);
      return;
    }
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(nt);
    for (int t = 0; t < nt; ++t) {
      const std::size_t a = B * t / nt, b = B * (t + 1) / nt;
      pool.emplace_back([this, &job, &errors, t, a, b] {
        try {
          rows(job, t, a, b);
        } catch (...) {
          errors[t] = std::current_exception();
        }
      });
    }
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  void integ(const Plant& p, const Eigen::Ref<const Vec>& q, const Vec& x, Vec& out) const {
    if (euclid_)
      out = q + x;
    else
      pinocchio::integrate(*p.model, q, x, out);
  }

  // τ_p + τ_f(x), τ_f = −b x − F_c tanh(x / v_s) in the numpy stepper's operation order.
  static void plant_torque(const Job& job, std::size_t r, const Vec& tau_p, const Vec& x,
                           Vec& out, double* F = nullptr) {
    if (job.nb == nullptr) {
      out = tau_p;
      return;
    }
    const Eigen::Index nv = x.size();
    const double* nb = job.nb + r * nv;
    const double* nfc = job.nfc + r * nv;
    const double* inv = job.inv + r * nv;
    for (Eigen::Index i = 0; i < nv; ++i) {
      const double tf = nb[i] * x[i] + nfc[i] * std::tanh(x[i] * inv[i]);
      if (F != nullptr) F[i] = tf;
      out[i] = tau_p[i] + tf;
    }
  }

  void rows(const Job& job, int thread, std::size_t a, std::size_t b) {
    Stage& s = stages_[thread];
    const int nq = nq_, nv = nv_, n = job.n;
    const double dt = job.dt, h2 = dt / 2.0, h6 = dt / 6.0;
    const std::size_t B = job.B;
    Vec q(nq), v(nv), qn(nq), vn(nv), tau_p(nv), tp(nv);
    for (std::size_t r = a; r < b; ++r) {
      const Plant& p = plants_[job.group[r]];
      Data& d = data(thread, job.group[r]);
      q = CMap(job.q + r * nq, nq);
      v = CMap(job.v + r * nv, nv);
      CMap tau(job.tau + r * nv, nv);
      job.failed[r] = 0;
      if (job.hit != nullptr)
        for (int j = 0; j < n; ++j) {
          const std::size_t o = (std::size_t(j) * B + r) * nq;
          std::fill(job.hit + o, job.hit + o + nq, int8_t(0));
        }
      for (int j = 0; j < n; ++j) {
        const std::size_t o = std::size_t(j) * B + r;
        if (job.ext != nullptr)
          tau_p = tau + CMap(job.ext + o * nv, nv);
        else
          tau_p = tau;
        Map(job.Q + o * nq, nq) = q;
        Map(job.V + o * nv, nv) = v;
        plant_torque(job, r, tau_p, v, tp, job.F == nullptr ? nullptr : job.F + o * nv);
        s.k1 = fd(p, d, s, q, v, tp, true);
        Map(job.A + o * nv, nv) = s.k1;
        if (j == job.steps) break;
        if (job.rk4) {
          s.x = h2 * v;
          integ(p, q, s.x, s.q2);
          s.v2 = v + h2 * s.k1;
          plant_torque(job, r, tau_p, s.v2, tp);
          s.k2 = fd(p, d, s, s.q2, s.v2, tp, true);
          s.x = h2 * s.v2;
          integ(p, q, s.x, s.q3);
          s.v3 = v + h2 * s.k2;
          plant_torque(job, r, tau_p, s.v3, tp);
          s.k3 = fd(p, d, s, s.q3, s.v3, tp, true);
          s.x = dt * s.v3;
          integ(p, q, s.x, s.q4);
          s.v4 = v + dt * s.k3;
          plant_torque(job, r, tau_p, s.v4, tp);
          s.k4 = fd(p, d, s, s.q4, s.v4, tp, true);
          s.x = h6 * (v + 2.0 * (s.v2 + s.v3) + s.v4);
          integ(p, q, s.x, qn);
          vn = v + h6 * (s.k1 + 2.0 * (s.k2 + s.k3) + s.k4);
        } else {
          vn = v + dt * s.k1;
          s.x = dt * vn;
          integ(p, q, s.x, qn);
        }
        if (job.lo != nullptr) clamp(job, o, qn, vn);
        q = qn;
        v = vn;
        if (!(v.squaredNorm() < job.bound2)) {
          job.failed[r] = j + 1;
          if (j + 1 < n) {
            const std::size_t o1 = std::size_t(j + 1) * B + r;
            Map(job.Q + o1 * nq, nq) = q;
            Map(job.V + o1 * nv, nv) = v;
          }
          break;
        }
      }
      Map(job.q_end + r * nq, nq) = q;
      Map(job.v_end + r * nv, nv) = v;
    }
  }

  // Joint stops after the step from sample j: clamp q to [lower, upper], zero the velocity that
  // points out, flag each clamp (at index j: the Python side reports sample j + 1).
  void clamp(const Job& job, std::size_t o, Vec& q, Vec& v) const {
    int8_t* hit = job.hit + o * nq_;
    double* hv = job.hit_v + o * nq_;
    for (int i = 0; i < nq_; ++i) {
      const bool up = q[i] > job.hi[i], down = q[i] < job.lo[i];
      if (!(up || down)) continue;
      const int64_t iv = job.v_index[i];
      hit[i] = 1;
      hv[i] = v[iv];
      if (up ? v[iv] > 0.0 : v[iv] < 0.0) v[iv] = 0.0;
      q[i] = up ? job.hi[i] : job.lo[i];
    }
  }

  std::vector<nb::object> objects_;
  std::vector<Plant> plants_;
  int threads_;
  bool rk4_;
  double dt_, bound2_;
  std::vector<int64_t> group_, v_index_;
  std::vector<double> nb_, nfc_, inv_, lo_, hi_;
  int nq_ = 0, nv_ = 0;
  bool euclid_ = true;
  std::vector<std::size_t> slot_;
  std::vector<std::vector<std::unique_ptr<Data>>> datas_;
  std::vector<Stage> stages_;
};

NB_MODULE(_stepper, m) {
  m.doc() = "pinarm's compiled plant stepper (see pinarm.simulation.plant.compiled)";
  m.attr("PINOCCHIO_VERSION") = PINARM_PINOCCHIO_VERSION;
  nb::class_<Plants>(m, "Plants")
      .def(nb::init<std::vector<nb::object>, int, bool, double, double>(), nb::arg("models"),
           nb::arg("threads"), nb::arg("rk4"), nb::arg("dt"), nb::arg("bound2"))
      .def_prop_ro("nq", &Plants::nq)
      .def_prop_ro("nv", &Plants::nv)
      .def_prop_ro("threads", &Plants::threads)
      .def_prop_ro("mimic", &Plants::mimic)
      .def("__len__", &Plants::size)
      .def("configure", &Plants::configure, nb::arg("group"), nb::arg("viscous").none(),
           nb::arg("coulomb").none(), nb::arg("inv_v_s").none(), nb::arg("lower").none(),
           nb::arg("upper").none(), nb::arg("v_index").none())
      .def("step", &Plants::step, nb::arg("q"), nb::arg("v"), nb::arg("tau"),
           nb::arg("ext").none(), nb::arg("n"), nb::arg("advance"), nb::arg("Q"), nb::arg("V"),
           nb::arg("A"), nb::arg("F").none(), nb::arg("hit").none(), nb::arg("hit_v").none(),
           nb::arg("q_end"), nb::arg("v_end"), nb::arg("failed"), nb::arg("threads"))
      .def("accel", &Plants::accel, nb::arg("plant"), nb::arg("q"), nb::arg("v"),
           nb::arg("tau"), nb::arg("out"), nb::arg("world"));
}
