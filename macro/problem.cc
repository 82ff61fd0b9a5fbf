#include "macro/problem.h"

#include "macro/atomic_file.h"
#include "macro/volumetric_projection.h"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace macro
{
using namespace dealii;

namespace
{
/// A Function times a constant (increments of scaled Dirichlet values).
template <int dim>
class ScaledFunction : public Function<dim>
{
 public:
  ScaledFunction(const Function<dim> *f, const double factor, const unsigned int n)
      : Function<dim>(n)
      , f_(f)
      , factor_(factor)
  {
  }
  double value(const Point<dim> &p, const unsigned int c) const override
  {
    return f_ ? factor_ * f_->value(p, c) : 0.0;
  }

 private:
  const Function<dim> *f_;
  double factor_;
};

/// Vertical displacement -ds of the footing, other components zero.
template <int dim>
class FootingIncrement : public Function<dim>
{
 public:
  explicit FootingIncrement(const double ds)
      : Function<dim>(dim)
      , ds_(ds)
  {
  }
  double value(const Point<dim> &, const unsigned int c) const override
  {
    return c == 1 ? -ds_ : 0.0;
  }

 private:
  double ds_;
};

template <int dim>
Strain3 to_3d(const SymmetricTensor<2, dim> &e)
{
  Strain3 r;
  for (unsigned int i = 0; i < dim; ++i)
    for (unsigned int j = i; j < dim; ++j)
      r[i][j] = e[i][j];
  return r;
}

double eval(const std::function<double(double)> &f, const double x, const double dflt)
{
  return f ? f(x) : dflt;
}
} // namespace

template <int dim>
Problem<dim>::Problem(MPI_Comm comm, const ProblemSettings<dim> &settings)
    : comm_(comm)
    , settings_(settings)
    , pcout_(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , timer_(comm, pcout_, TimerOutput::never, TimerOutput::wall_times)
    , tria_(comm)
    , dof_handler_(tria_)
    , quadrature_(settings.solver.fe_degree +
                  (settings.solver.reduced_integration ? 0 : 1))
{
  if (settings.solver.fe_degree < 1 || settings.solver.fe_degree > 2)
    throw std::invalid_argument("macro::Problem: FE degree " +
                                std::to_string(settings.solver.fe_degree) +
                                " not in [1, 2]");
  if (settings.solver.reduced_integration && settings.solver.fe_degree < 2)
    throw std::invalid_argument(
        "macro::Problem: reduced integration needs FE degree 2 (Q1 with one Gauss "
        "point has hourglass modes; use B-bar or degree 2)");
}

template <int dim>
Problem<dim>::~Problem()
{
  qp_data_.clear();
  dof_handler_.clear();
}

template <int dim>
void Problem<dim>::check_mesh() const
{
  // det J at the vertices and at the Gauss points of every cell: an inverted
  // or degenerate cell has det J <= 0 somewhere.
  FE_Q<dim> fe_q(1);
  QTrapezoid<1> trap;
  QIterated<dim> q_vertices(trap, 1);
  QGauss<dim> q_gauss(3);
  std::string local_error;
  for (const Quadrature<dim> *q : {&static_cast<const Quadrature<dim> &>(q_vertices),
                                   &static_cast<const Quadrature<dim> &>(q_gauss)})
  {
    FEValues<dim> fv(fe_q, *q, update_jacobians | update_quadrature_points);
    for (const auto &cell : tria_.active_cell_iterators())
      if (cell->is_locally_owned() && local_error.empty())
      {
        fv.reinit(cell);
        for (unsigned int k = 0; k < q->size(); ++k)
        {
          const double det = determinant(Tensor<2, dim>(fv.jacobian(k)));
          if (!(det > 1e-14 * std::pow(cell->diameter(), dim)))
          {
            std::ostringstream os;
            os << "mesh error: cell " << cell->id() << " with centre (" << cell->center()
               << ") is inverted or degenerate (Jacobian determinant " << det << " at ("
               << fv.quadrature_point(k)
               << ")); fix the vertex order or the mesh transformation";
            local_error = os.str();
            break;
          }
        }
      }
  }
  const auto all = Utilities::MPI::all_gather(comm_, local_error);
  for (const auto &e : all)
    if (!e.empty())
      throw std::runtime_error(e);
}

template <int dim>
void Problem<dim>::make_constraints(AffineConstraints<double> &c,
                                    const LoadStage *stage,
                                    const double lambda_old,
                                    const double lambda_new) const
{
  c.clear();
  c.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, c);
  if (settings_.footing.half_width > 0.0)
  {
    const double ds = stage ? eval(stage->settlement, lambda_new, 0.0) -
                                  eval(stage->settlement, lambda_old, 0.0)
                            : 0.0;
    ComponentMask mask(dim, settings_.footing.rough);
    mask.set(1, true);
    VectorTools::interpolate_boundary_values(
        dof_handler_, 6, FootingIncrement<dim>(ds), c, mask);
  }
  const double dd = stage ? eval(stage->dirichlet, lambda_new, 1.0) -
                                eval(stage->dirichlet, lambda_old, 1.0)
                          : 0.0;
  for (const auto &bc : settings_.dirichlet)
  {
    const ScaledFunction<dim> f(stage ? bc.value.get() : nullptr, dd, dim);
    const ComponentMask mask = bc.mask.size() == 0 ? ComponentMask(dim, true) : bc.mask;
    VectorTools::interpolate_boundary_values(dof_handler_, bc.boundary_id, f, c, mask);
  }
  c.close();
}

template <int dim>
void Problem<dim>::setup_system()
{
  TimerOutput::Scope t(timer_, "setup");
  // Footing faces: surface faces (id 3) with centre x < half width get id 6.
  if (settings_.footing.half_width > 0.0)
  {
    bool edge_vertex = false;
    for (const auto &cell : tria_.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 3)
        {
          if (cell->face(f)->center()[0] < settings_.footing.half_width)
            cell->face(f)->set_boundary_id(6);
          for (const auto v : cell->face(f)->vertex_indices())
            if (std::abs(cell->face(f)->vertex(v)[0] - settings_.footing.half_width) <
                1e-9 * settings_.footing.half_width)
              edge_vertex = true;
        }
    if (Utilities::MPI::max(edge_vertex ? 1 : 0, comm_) == 0)
      pcout_ << "warning: no mesh vertex at the footing edge x = "
             << settings_.footing.half_width
             << " m; the footing covers the surface faces whose centre lies inside\n";
  }

  fe_ = std::make_unique<FESystem<dim>>(FE_Q<dim>(settings_.solver.fe_degree), dim);
  dof_handler_.distribute_dofs(*fe_);
  owned_    = dof_handler_.locally_owned_dofs();
  relevant_ = DoFTools::extract_locally_relevant_dofs(dof_handler_);

  make_constraints(zero_constraints_, nullptr, 0.0, 0.0);

  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, zero_constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  matrix_.reinit(owned_, owned_, dsp, comm_);

  rhs_.reinit(owned_, comm_);
  f_int_.reinit(owned_, comm_);
  f_ext_.reinit(owned_, comm_);
  owned_solution_.reinit(owned_, comm_);
  committed_.reinit(owned_, comm_);
  solution_.reinit(owned_, relevant_, comm_);
  // explicit dynamics: repartition() and restarts carry them over
  velocity_.reinit(owned_, comm_);
  mass_.reinit(owned_, comm_);

  footing_dofs_.clear();
  footing_area_ = 0.0;
  if (settings_.footing.half_width > 0.0)
  {
    ComponentMask my(dim, false);
    my.set(1, true);
    footing_dofs_ = DoFTools::extract_boundary_dofs(dof_handler_, my, {6}) & owned_;
    double area   = 0.0;
    for (const auto &cell : tria_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 6)
            area += cell->face(f)->measure();
    footing_area_ = Utilities::MPI::sum(area, comm_);
    if (footing_area_ <= 0.0)
      throw std::runtime_error("macro::Problem: the footing of half width " +
                               std::to_string(settings_.footing.half_width) +
                               " m covers no surface face of the mesh");
  }
  system_ready_ = true;
}

template <int dim>
void Problem<dim>::setup_quadrature_point_data(const MaterialFactory<dim> &factory,
                                               const double reduction)
{
  TimerOutput::Scope t(timer_, "material setup");
  FEValues<dim> fv(*fe_, quadrature_, update_quadrature_points);
  unsigned int n = 0;
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      qp_data_.initialize(cell, quadrature_.size());
      auto data = qp_data_.get_data(cell);
      for (unsigned int q = 0; q < quadrature_.size(); ++q)
      {
        data[q]->point = factory(fv.quadrature_point(q), reduction);
        if (!data[q]->point)
          throw std::runtime_error(
              "macro::Problem: the material factory returned no point");
        data[q]->was_failed = false;
        ++n;
      }
    }
  n_qp_global_ = Utilities::MPI::sum(n, comm_);
}

template <int dim>
void Problem<dim>::setup(const MaterialFactory<dim> &factory, const double reduction)
{
  if (!system_ready_)
  {
    check_mesh();
    setup_system();
    wall_.restart();
    pcout_ << "macro: " << tria_.n_global_active_cells() << " cells, "
           << dof_handler_.n_dofs() << " dofs, FE_Q(" << settings_.solver.fe_degree
           << "), " << Utilities::MPI::n_mpi_processes(comm_) << " rank(s)\n";
  }
  setup_quadrature_point_data(factory, reduction);
  reduction_             = reduction;
  balanced_              = false;
  owned_solution_        = 0.0;
  committed_             = 0.0;
  solution_              = owned_solution_;
  reaction_              = 0.0;
  committed_reaction_    = 0.0;
  velocity_              = 0.0;
  kinetic_energy_        = 0.0;
  external_work_         = 0.0;
  largest_loading_speed_ = 0.0;
}

template <int dim>
typename Problem<dim>::Loads Problem<dim>::loads_at(const LoadStage &stage,
                                                    const double lambda)
{
  Loads l;
  l.gravity = eval(stage.gravity, lambda, 0.0);
  if (stage.suction)
  {
    const auto field = stage.suction;
    l.suction        = [field, lambda](const double y) { return field(y, lambda); };
  }
  return l;
}

namespace
{
/// Per-thread work space of Problem::assemble_system (run_in_order: a
/// copy per thread, made by the copy constructor).
template <int dim>
struct AssemblyScratch
{
  AssemblyScratch(const FiniteElement<dim> &fe,
                  const Quadrature<dim> &quadrature,
                  const Quadrature<dim - 1> &face_quadrature,
                  const unsigned int degree)
      : fv(fe,
           quadrature,
           update_values | update_gradients | update_quadrature_points |
               update_JxW_values)
      , ff(fe, face_quadrature, update_values | update_normal_vectors | update_JxW_values)
      , bbar(degree)
      , degree(degree)
      , eps(quadrature.size())
      , theta(quadrature.size())
      , theta_bar(quadrature.size())
      , b_op(fe.n_dofs_per_cell())
      , c_b(fe.n_dofs_per_cell())
  {
  }
  AssemblyScratch(const AssemblyScratch &o)
      : AssemblyScratch(
            o.fv.get_fe(), o.fv.get_quadrature(), o.ff.get_quadrature(), o.degree)
  {
  }
  FEValues<dim> fv;
  FEFaceValues<dim> ff;
  VolumetricProjection<dim> bbar;
  unsigned int degree;
  std::vector<SymmetricTensor<2, dim>> eps;
  std::vector<double> theta, theta_bar;
  // strain operators as 3D tensors (plane strain: zz = 0, or the B-bar term)
  std::vector<Strain3> b_op, c_b;
};

/// work(item, scratch, copy) for every item, on `n_threads` threads, and
/// copy(copy) serially on the calling thread in the items' order, so that
/// sums come out bit for bit as with one thread. Every item runs with a fresh
/// copy of `sample_scratch`: FEValues::reinit reuses the mapping data of the
/// cell before when the cell is a translation of it (deal.II's
/// CellSimilarity), which changes the round-off, and the cell before would
/// depend on the threads and on the partition (with blocks of a rank's cells
/// the explicit footing of mpi/macro_repartition moved by 1.4e-4 after a
/// repartitioning; with a fresh FEValues per cell by 2e-13).
///
/// With more than one thread, `n_threads` workers take the items one by one
/// (so that they stay busy when items cost unequally: DEM cells), and the
/// calling thread applies each copy as soon as it and all before it are done.
/// There is no barrier until the last item: a worker waits only when the
/// item it would take is `window` items ahead of the oldest copy not yet
/// applied (the copies live in a ring of `window` slots, the memory bound).
/// Until Dec 25 the threads were joined after every batch of 4 x threads
/// items, and each batch waited for its slowest cell: a 2-thread explicit DEM
/// footing kept 1.33-1.51 cores busy.
template <class Item, class Scratch, class Copy, class Work, class Copier>
void run_in_order(const std::vector<Item> &items,
                  const unsigned int n_threads,
                  const std::size_t window,
                  const Scratch &sample_scratch,
                  const Copy &sample_copy,
                  const Work &work,
                  const Copier &copy)
{
  const std::size_t n = items.size();
  const unsigned int threads =
      static_cast<unsigned int>(std::min<std::size_t>(std::max(1u, n_threads), n));
  if (threads <= 1)
  {
    Copy c(sample_copy);
    for (std::size_t k = 0; k < n; ++k)
    {
      Scratch scratch(sample_scratch); // fresh for every item (see above)
      work(items[k], scratch, c);
      copy(c);
    }
    return;
  }
  const std::size_t slots = std::min(n, std::max<std::size_t>(window, threads));
  std::vector<Copy> copies(slots, sample_copy);
  std::vector<char> done(slots, 0); // copies[k % slots] holds item k's result
  std::mutex mutex;
  std::condition_variable ready, room; // for the copier, for the workers
  std::size_t next = 0, applied = 0;   // under `mutex`
  bool stop = false;
  std::exception_ptr failed; // of a worker's work
  auto run = [&]
  {
    for (;;)
    {
      std::size_t k;
      {
        std::unique_lock<std::mutex> lock(mutex);
        room.wait(lock, [&] { return stop || next >= n || next < applied + slots; });
        if (stop || next >= n)
          return;
        k = next++;
      }
      try
      {
        Scratch scratch(sample_scratch); // fresh for every item (see above)
        work(items[k], scratch, copies[k % slots]);
        std::lock_guard<std::mutex> lock(mutex);
        done[k % slots] = 1;
      }
      catch (...)
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failed)
          failed = std::current_exception();
        stop = true;
      }
      ready.notify_one();
      room.notify_all();
    }
  };
  std::vector<std::thread> pool;
  auto finish = [&]
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    room.notify_all();
    for (auto &t : pool)
      t.join();
  };
  try
  {
    for (unsigned int t = 0; t < threads; ++t)
      pool.emplace_back(run);
    for (std::size_t k = 0; k < n; ++k)
    {
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready.wait(lock, [&] { return stop || done[k % slots] != 0; });
        if (!done[k % slots])
          break; // a worker failed
      }
      copy(copies[k % slots]);
      {
        std::lock_guard<std::mutex> lock(mutex);
        done[k % slots] = 0;
        ++applied;
      }
      room.notify_all();
    }
  }
  catch (...)
  {
    finish();
    throw;
  }
  finish();
  if (failed)
    std::rethrow_exception(failed);
}

/// One cell's contribution, added to the global system in the cells' order.
struct AssemblyCopy
{
  explicit AssemblyCopy(const unsigned int n_dofs)
      : matrix(n_dofs, n_dofs)
      , rhs(n_dofs)
      , internal(n_dofs)
      , external(n_dofs)
      , dofs(n_dofs)
  {
  }
  FullMatrix<double> matrix;
  Vector<double> rhs, internal, external; // f_ext - f_int, f_int, f_ext
  std::vector<types::global_dof_index> dofs;
  bool ok = true;
  std::string failure;      ///< the first failed point of the cell (empty: none)
  std::exception_ptr error; ///< an exception the worker caught
};

/// "point q of cell ID at (x, y) m: why", the message of a failed point.
template <int dim>
std::string describe_failed_point(const unsigned int q,
                                  const CellId &cell,
                                  const Point<dim> &x,
                                  const std::string &why)
{
  std::ostringstream os;
  os << "point " << q << " of cell " << cell << " at (";
  for (unsigned int d = 0; d < dim; ++d)
    os << (d ? ", " : "") << x[d];
  os << ") m" << (why.empty() ? "" : ": " + why);
  return os.str();
}
} // namespace

template <int dim>
Tensor<1, dim> Problem<dim>::body_force(const Point<dim> &x,
                                        const MaterialPoint &point,
                                        const Loads &loads,
                                        const double suction) const
{
  const double gravity = loads.gravity;
  if (gravity == 0.0)
    return Tensor<1, dim>();
  // the point's own S_r (a wet DEM cell at its current suction) first, then
  // Material's S_r(s) at the stage's suction, then the constant
  const double own_sr =
      settings_.body_force_at_saturation ? point.degree_of_saturation() : -1.0;
  if (own_sr >= 0.0)
    return gravity * settings_.body_force_at_saturation(x, own_sr);
  if (loads.suction && settings_.body_force_at_suction)
    return gravity * settings_.body_force_at_suction(x, suction);
  if (settings_.body_force)
    return gravity * settings_.body_force(x);
  return Tensor<1, dim>();
}

template <int dim>
template <class CellIterator, class Scratch, class Copy>
void Problem<dim>::assemble_cell(const CellIterator &cell,
                                 const std::vector<double> &dof_values,
                                 Scratch &sc,
                                 Copy &c,
                                 const bool with_matrix,
                                 const Loads &loads)
{
  const FEValuesExtractors::Vector disp(0);
  const unsigned int n_dofs = fe_->n_dofs_per_cell();
  const unsigned int n_q    = quadrature_.size();
  const bool use_bbar       = settings_.solver.b_bar;
  const Strain3 I3          = unit_symmetric_tensor<3>();

  FEValues<dim> &fv = sc.fv;
  fv.reinit(cell);
  c.matrix   = 0.0;
  c.internal = 0.0;
  c.external = 0.0;
  fv[disp].get_function_symmetric_gradients_from_local_dof_values(dof_values, sc.eps);
  if (use_bbar)
  {
    sc.bbar.reinit(fv);
    for (unsigned int q = 0; q < n_q; ++q)
      sc.theta[q] = trace(sc.eps[q]);
    sc.bbar.project(sc.theta, sc.theta_bar);
  }
  auto data = qp_data_.get_data(cell);
  for (unsigned int q = 0; q < n_q; ++q)
  {
    Strain3 e = to_3d<dim>(sc.eps[q]);
    if (use_bbar)
      e += (sc.theta_bar[q] - sc.theta[q]) / 3.0 * I3;
    MaterialPoint &point = *data[q]->point;
    double suction       = 0.0; // of this trial, when the stage changes it
    if (loads.suction)
    {
      // the field is checked before the run (s >= 0): every rank gets here
      suction = loads.suction(fv.quadrature_point(q)[1]);
      if (!point.set_suction(suction))
        throw std::runtime_error(
            "macro::Problem: a stage changes the suction, but the material "
            "point at a quadrature point cannot follow a suction change");
    }
    MaterialResponse r;
    std::string why;
    try
    {
      r = point.trial(e);
    }
    catch (const std::exception &x)
    {
      r.ok = false; // e.g. no convergence of a local iteration: cut the step
      why  = x.what();
    }
    c.ok = c.ok && r.ok;
    if (!r.ok)
    {
      if (c.failure.empty()) // the first of this cell
        c.failure = describe_failed_point(q,
                                          cell->id(),
                                          fv.quadrature_point(q),
                                          why.empty() ? point.last_trial_problem() : why);
      continue;
    }
    const double jxw       = fv.JxW(q);
    const Tensor<1, dim> b = body_force(fv.quadrature_point(q), point, loads, suction);
    for (unsigned int i = 0; i < n_dofs; ++i)
    {
      sc.b_op[i] = to_3d<dim>(fv[disp].symmetric_gradient(i, q));
      if (use_bbar)
        sc.b_op[i] += (sc.bbar.div_bar(i, q) - sc.bbar.div(i, q)) / 3.0 * I3;
      c.internal(i) += (sc.b_op[i] * r.stress) * jxw;
      c.external(i) += (fv[disp].value(i, q) * b) * jxw;
    }
    if (with_matrix)
    {
      for (unsigned int i = 0; i < n_dofs; ++i)
        sc.c_b[i] = r.tangent * sc.b_op[i];
      for (unsigned int i = 0; i < n_dofs; ++i)
        for (unsigned int j = 0; j < n_dofs; ++j)
          c.matrix(i, j) += (sc.b_op[i] * sc.c_b[j]) * jxw;
    }
  }
  add_surcharge(cell, sc.ff, c.external);
  cell->get_dof_indices(c.dofs);
  for (unsigned int i = 0; i < n_dofs; ++i)
    c.rhs(i) = c.external(i) - c.internal(i);
}

template <int dim>
template <class CellIterator>
void Problem<dim>::add_surcharge(const CellIterator &cell,
                                 FEFaceValues<dim> &ff,
                                 Vector<double> &external) const
{
  const double surcharge = settings_.surcharge;
  if (surcharge == 0.0 || !cell->at_boundary())
    return;
  const FEValuesExtractors::Vector disp(0);
  for (const unsigned int f : cell->face_indices())
    if (cell->face(f)->at_boundary() &&
        cell->face(f)->boundary_id() == settings_.surcharge_id)
    {
      ff.reinit(cell, f);
      for (unsigned int q = 0; q < ff.n_quadrature_points; ++q)
      {
        const Tensor<1, dim> t = -surcharge * ff.normal_vector(q);
        for (unsigned int i = 0; i < external.size(); ++i)
          external(i) += (ff[disp].value(i, q) * t) * ff.JxW(q);
      }
    }
}

template <int dim>
typename Problem<dim>::Norms
Problem<dim>::assemble_system(const bool with_matrix,
                              const AffineConstraints<double> &constraints,
                              const Loads &loads)
{
  TimerOutput::Scope t(timer_, "assembly");
  if (with_matrix)
    matrix_ = 0.0;
  rhs_   = 0.0;
  f_int_ = 0.0;
  f_ext_ = 0.0;
  point_failure_.clear();

  // One cell: its points' trials (the DEM cells run here) and its matrix and
  // forces. Cells run on SolverSettings::threads threads (fe2: Macro/Threads
  // per rank); each point belongs to one cell, so no two threads touch it.
  using Iterator = FilteredIterator<typename DoFHandler<dim>::active_cell_iterator>;
  struct Item
  {
    Iterator cell;
    std::vector<double> dof_values; ///< of solution_, read before the threads start
  };
  auto worker = [&](const Item &item, AssemblyScratch<dim> &sc, AssemblyCopy &c)
  {
    c.ok = true;
    c.failure.clear();
    c.error = nullptr;
    try
    {
      assemble_cell(item.cell, item.dof_values, sc, c, with_matrix, loads);
    }
    catch (...)
    {
      c.error = std::current_exception();
    }
  };
  // Serial and in the cells' order, whatever the threads: the sums (and thus
  // the results) are bit for bit those of one thread.
  bool ok = true;
  std::exception_ptr error;
  auto copier = [&](const AssemblyCopy &c)
  {
    if (c.error)
    {
      if (!error)
        error = c.error;
      return;
    }
    ok = ok && c.ok;
    if (!c.failure.empty() && point_failure_.empty())
      point_failure_ = c.failure;
    if (with_matrix)
      constraints.distribute_local_to_global(c.matrix, c.rhs, c.dofs, matrix_, rhs_);
    else
      constraints.distribute_local_to_global(c.rhs, c.dofs, rhs_);
    f_int_.add(c.dofs, c.internal);
    f_ext_.add(c.dofs, c.external);
  };
  const QGauss<dim - 1> face_quadrature(settings_.solver.fe_degree + 1);
  const AssemblyScratch<dim> sample(
      *fe_, quadrature_, face_quadrature, settings_.solver.fe_degree);
  // The cells' dof values are read here, on one thread: reading a PETSc
  // vector is not thread-safe (VecGhostGetLocalForm and VecGetArray change
  // its reference counts and locks; reads from two threads corrupted the
  // heap after hours of a 2-thread explicit run).
  std::vector<Item> cells;
  for (auto it =
           Iterator(IteratorFilters::LocallyOwnedCell(), dof_handler_.begin_active());
       it != Iterator(IteratorFilters::LocallyOwnedCell(), dof_handler_.end());
       ++it)
  {
    cells.push_back({it, std::vector<double>(fe_->n_dofs_per_cell())});
    auto &values = cells.back().dof_values;
    it->get_dof_values(solution_, values.begin(), values.end());
  }
  // The ring of copies: 64 per thread, at most ~32 MiB (a copy holds the
  // cell's matrix and three vectors of doubles and its dof indices: 3.3 kB
  // for a 2D Q2 cell of 18 dofs, 55 kB for a 3D Q2 cell of 81 dofs).
  const std::size_t n_dofs     = fe_->n_dofs_per_cell();
  const std::size_t copy_bytes = sizeof(AssemblyCopy) +
                                 sizeof(double) * n_dofs * (n_dofs + 3) +
                                 sizeof(types::global_dof_index) * n_dofs;
  const std::size_t threads = std::max(1u, settings_.solver.threads);
  const std::size_t window =
      std::max(2 * threads, std::min(64 * threads, (std::size_t(32) << 20) / copy_bytes));
  run_in_order(cells,
               settings_.solver.threads,
               window,
               sample,
               AssemblyCopy(fe_->n_dofs_per_cell()),
               worker,
               copier);
  // an exception of a cell's work (a stage its points cannot follow), raised
  // on the assembling thread
  if (error)
    std::rethrow_exception(error);
  return finish_assembly(with_matrix, ok);
}

template <int dim>
typename Problem<dim>::Norms Problem<dim>::finish_assembly(const bool with_matrix,
                                                           const bool points_ok)
{
  if (with_matrix)
    matrix_.compress(VectorOperation::add);
  rhs_.compress(VectorOperation::add);
  if (balanced_)
    rhs_.add(-1.0, balance_);
  f_int_.compress(VectorOperation::add);
  f_ext_.compress(VectorOperation::add);

  Norms n;
  n.points_ok = Utilities::MPI::min(points_ok ? 1 : 0, comm_) == 1;
  n.residual  = rhs_.l2_norm();
  n.scale     = f_int_.l2_norm() + f_ext_.l2_norm();
  return n;
}

template <int dim>
unsigned int Problem<dim>::solve(LA::MPI::Vector &increment,
                                 const AffineConstraints<double> &constraints)
{
  TimerOutput::Scope t(timer_, "linear solver");
  const auto &s    = settings_.solver;
  unsigned int its = 1;
  if (s.linear_solver == LinearSolver::direct)
  {
    SolverControl sc;
    PETScWrappers::SparseDirectMUMPS solver(sc, comm_);
    solver.solve(matrix_, increment, rhs_);
  }
  else
  {
    SolverControl sc(s.max_linear_iterations, s.linear_tolerance * rhs_.l2_norm());
    PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
    data.symmetric_operator = s.linear_solver == LinearSolver::cg;
    data.strong_threshold   = dim == 2 ? 0.25 : 0.5;
    PETScWrappers::PreconditionBoomerAMG prec(matrix_, data);
    if (s.linear_solver == LinearSolver::cg)
    {
      PETScWrappers::SolverCG solver(sc, comm_);
      solver.solve(matrix_, increment, rhs_, prec);
    }
    else
    {
      PETScWrappers::SolverGMRES solver(sc, comm_);
      solver.solve(matrix_, increment, rhs_, prec);
    }
    its = sc.last_step();
  }
  constraints.distribute(increment);
  return its;
}

template <int dim>
bool Problem<dim>::solve_step(const LoadStage &stage,
                              const double lambda_old,
                              const double lambda_new,
                              unsigned int &iterations,
                              bool &at_noise_floor,
                              double &residual_ratio)
{
  at_noise_floor = false;
  make_constraints(step_constraints_, &stage, lambda_old, lambda_new);
  const Loads gravity = loads_at(stage, lambda_new);
  const auto &s       = settings_.solver;
  LA::MPI::Vector du(owned_, comm_);
  double previous = -1.0;
  // The best admissible iterate (from iteration 1 on, where the step's
  // constraints hold): the state kept when Newton ends at the noise floor.
  LA::MPI::Vector best(owned_, comm_);
  double best_residual = -1.0, best_scale = 0.0;
  unsigned int best_it = 0, since_best = 0, done = 0;
  for (unsigned int it = 0; it <= s.max_newton_iterations; ++it)
  {
    done          = it;
    const auto &c = it == 0 ? step_constraints_ : zero_constraints_;
    Norms n       = assemble_system(true, c, gravity);
    if (!n.points_ok || !std::isfinite(n.residual))
      return false;
    if (s.verbose)
      pcout_ << "    newton " << it << "  |r| " << n.residual << "  scale " << n.scale
             << "\n";
    if (it > 0)
    {
      if (s.line_search && previous > 0.0 && n.residual > previous)
      {
        // Backtrack along the last increment while the residual does not fall.
        double alpha = 1.0;
        for (unsigned int k = 0; k < 4 && n.residual > previous; ++k)
        {
          alpha *= 0.5;
          owned_solution_.add(-alpha, du);
          solution_ = owned_solution_;
          n         = assemble_system(true, c, gravity);
          if (!n.points_ok || !std::isfinite(n.residual))
            return false;
        }
        if (s.verbose)
          pcout_ << "    line search (step x " << alpha << ")  |r| " << n.residual
                 << "  scale " << n.scale << "\n";
      }
      residual_ratio = n.residual / std::max(n.scale, 1e-300);
      if (n.residual <= std::max(s.newton_tolerance * n.scale, s.newton_abs_tolerance))
      {
        iterations = it;
        return true;
      }
      const bool stagnating = s.newton_noise_tolerance > 0.0 && it >= 2 &&
                              previous > 0.0 &&
                              n.residual <= s.newton_noise_tolerance * n.scale &&
                              n.residual > s.newton_stagnation_ratio * previous;
      if (best_residual < 0.0 || n.residual < best_residual)
      {
        best_residual = n.residual;
        best_scale    = n.scale;
        best          = owned_solution_;
        best_it       = it;
        since_best    = 0;
      }
      else
        ++since_best;
      if (stagnating || (s.newton_patience > 0 && since_best >= s.newton_patience))
        break; // to the best iterate below
      previous = n.residual;
    }
    if (it == s.max_newton_iterations)
      break;
    du = 0.0;
    try
    {
      solve(du, c);
    }
    catch (const std::exception &e)
    {
      pcout_ << "  linear solver failed: " << e.what() << "\n";
      return false;
    }
    owned_solution_.add(1.0, du);
    solution_ = owned_solution_;
  }
  if (s.newton_noise_tolerance > 0.0 && best_residual >= 0.0 &&
      best_residual <= s.newton_noise_tolerance * best_scale)
  {
    Norms n{best_residual, best_scale, true};
    if (best_it != done)
    {
      // Back to the best iterate; the points are re-evaluated there, so that
      // their trial states (committed next) belong to the accepted solution.
      owned_solution_ = best;
      solution_       = owned_solution_;
      n               = assemble_system(false, zero_constraints_, gravity);
      if (s.verbose)
        pcout_ << "    back to iteration " << best_it << "  |r| " << n.residual
               << "  scale " << n.scale << "\n";
    }
    if (n.points_ok && std::isfinite(n.residual) &&
        n.residual <= s.newton_noise_tolerance * n.scale)
    {
      iterations     = done;
      at_noise_floor = true;
      residual_ratio = n.residual / std::max(n.scale, 1e-300);
      return true;
    }
  }
  return false;
}

template <int dim>
bool Problem<dim>::impl_ex_step(const LoadStage &stage,
                                const double lambda_old,
                                const double lambda_new,
                                unsigned int &iterations,
                                double &residual_ratio)
{
  make_constraints(step_constraints_, &stage, lambda_old, lambda_new);
  const Loads gravity = loads_at(stage, lambda_new);
  // The committed state's tangent, and its residual under the new loads: the
  // out-of-balance force the last step left is corrected in this solve.
  Norms n = assemble_system(true, step_constraints_, gravity);
  if (!n.points_ok || !std::isfinite(n.residual))
    return false;
  LA::MPI::Vector du(owned_, comm_);
  try
  {
    solve(du, step_constraints_);
  }
  catch (const std::exception &e)
  {
    pcout_ << "  linear solver failed: " << e.what() << "\n";
    return false;
  }
  owned_solution_.add(1.0, du);
  solution_        = owned_solution_;
  const double tol = settings_.solver.impl_ex_tolerance;
  // Corrector iterations with the same (committed) matrix K_n: the
  // fixed-point map x <- x + g(x), g = K_n^{-1} r(x) (assemble_system without
  // a matrix leaves K_n as it is). With impl_ex_acceleration = m > 0 the
  // update mixes the last m corrections (Anderson, type II): with
  // dG_j = g_{j+1} - g_j and dX_j = x_{j+1} - x_j, gamma minimises
  // |g - dG gamma| and x <- x + g - (dX + dG) gamma.
  const unsigned int depth = settings_.solver.impl_ex_acceleration;
  std::vector<LA::MPI::Vector> dG, dX;
  LA::MPI::Vector g_old(owned_, comm_), x_old(owned_, comm_);
  double last_residual = -1.0; // of the previous iteration
  for (unsigned int it = 1;; ++it)
  {
    n = assemble_system(false, zero_constraints_, gravity);
    if (!n.points_ok || !std::isfinite(n.residual))
      return false;
    residual_ratio = n.residual / std::max(n.scale, 1e-300);
    if (settings_.solver.verbose)
      pcout_ << "    impl-ex " << it << "  |r| " << n.residual << "  scale " << n.scale
             << (depth > 0 ? "  mixing " + std::to_string(dG.size()) : std::string())
             << "\n";
    iterations = it;
    // Stop at half the tolerance, or inside it once an iteration gains less
    // than 20 %: the corrector has stagnated, and further solves only cost.
    const bool stalled = last_residual > 0.0 && n.residual > 0.8 * last_residual;
    const bool rising  = last_residual > 0.0 && n.residual > last_residual;
    if (it >= settings_.solver.impl_ex_iterations || residual_ratio <= 0.5 * tol ||
        (stalled && residual_ratio <= tol))
      break;
    last_residual = n.residual;
    try
    {
      du = 0.0;
      solve(du, zero_constraints_);
    }
    catch (const std::exception &e)
    {
      pcout_ << "  linear solver failed: " << e.what() << "\n";
      return false;
    }
    if (depth > 0)
    {
      // a rising residual means the mixed directions no longer describe the
      // map (DEM noise, a point that changed regime): start the history anew
      if (rising)
      {
        dG.clear();
        dX.clear();
      }
      else if (it > 1)
      {
        dG.emplace_back(du);
        dG.back().add(-1.0, g_old);
        dX.emplace_back(owned_solution_);
        dX.back().add(-1.0, x_old);
        if (dG.size() > depth)
        {
          dG.erase(dG.begin());
          dX.erase(dX.begin());
        }
      }
      g_old = du;
      x_old = owned_solution_;
      if (!dG.empty())
      {
        const unsigned int k = dG.size();
        FullMatrix<double> A(k, k);
        Vector<double> b(k), gamma(k);
        double trace = 0.0;
        for (unsigned int i = 0; i < k; ++i)
        {
          for (unsigned int j = 0; j <= i; ++j)
            A(i, j) = A(j, i) = dG[i] * dG[j];
          b(i) = dG[i] * du;
          trace += A(i, i);
        }
        // Tikhonov shift: nearly parallel corrections stay solvable
        for (unsigned int i = 0; i < k; ++i)
          A(i, i) += 1e-10 * trace + 1e-300;
        A.gauss_jordan();
        A.vmult(gamma, b);
        for (unsigned int j = 0; j < k; ++j)
        {
          du.add(-gamma(j), dX[j]);
          du.add(-gamma(j), dG[j]);
        }
      }
    }
    owned_solution_.add(1.0, du);
    solution_ = owned_solution_;
  }
  return tol <= 0.0 || residual_ratio <= tol;
}

template <int dim>
void Problem<dim>::update_lumped_mass()
{
  // Row sums of |K_ij| (Gershgorin): omega_max^2 <= max_i sum_j |K_ij| / m_i.
  const double factor = settings_.solver.explicit_dynamics.mass_safety / 4.0;
  for (const auto i : owned_)
  {
    double sum = 0.0;
    for (auto e = matrix_.begin(i); e != matrix_.end(i); ++e)
      sum += std::abs(e->value());
    // never below an earlier mass of the stage: the committed tangent of a
    // point past its peak is soft, but the point unloads (or regains
    // contacts) along a stiff branch within the load step, and a mass from
    // the soft tangent alone lets that branch oscillate unstably
    mass_(i) = std::max(static_cast<double>(mass_(i)), factor * sum);
  }
  mass_.compress(VectorOperation::insert);
}

template <int dim>
bool Problem<dim>::explicit_step(const LoadStage &stage,
                                 const double lambda_old,
                                 const double lambda_new,
                                 unsigned int &time_steps,
                                 double &residual_ratio,
                                 double &motion_ratio)
{
  const ExplicitSettings &ex = settings_.solver.explicit_dynamics;
  const unsigned int n_sub   = std::max(1u, ex.substeps);
  const bool hold_motion     = ex.motion_tolerance > 0.0;
  const unsigned int n_hold  = ex.tolerance > 0.0 || hold_motion ? ex.hold_substeps : 0;
  time_steps                 = 0;
  // the step's start, for the loading's velocity (the motion hold)
  const LA::MPI::Vector u_start = owned_solution_;
  double v_load = 0.0, v_max = 0.0;
  // the largest velocity component of the free dofs (the prescribed ones move
  // at the loading rate during the loading and are at rest in the hold)
  auto free_speed = [&]
  {
    double v = 0.0;
    for (const auto i : owned_)
      if (!zero_constraints_.is_constrained(i))
        v = std::max(v, std::abs(static_cast<double>(velocity_(i))));
    return Utilities::MPI::max(v, comm_);
  };
  // the loading's velocity: the largest displacement component since the
  // step's start over the loading's time steps
  auto loading_speed = [&]
  {
    LA::MPI::Vector d = owned_solution_;
    d.add(-1.0, u_start);
    return d.linfty_norm() / n_sub;
  };
  // The committed state: its tangent scales the mass, its residual drives the
  // first time step.
  Norms n = assemble_system(true, zero_constraints_, loads_at(stage, lambda_old));
  if (!n.points_ok || !std::isfinite(n.residual))
    return false;
  update_lumped_mass();
  LA::MPI::Vector du(owned_, comm_);
  // the prescribed increment of one time step (the stages' prescribed
  // displacements are linear in lambda, so it is the same in every time step)
  make_constraints(step_constraints_,
                   &stage,
                   lambda_old,
                   lambda_old + (lambda_new - lambda_old) / n_sub);
  // k <= n_sub: loading time steps; then the hold with the boundary fixed
  // until the out-of-balance force is inside the tolerance
  // the velocity the rest and runaway checks compare with: the loading's,
  // at least the stage's reference (LoadStage::motion_reference)
  double v_ref = 0.0;
  for (unsigned int k = 1; k <= n_sub + n_hold; ++k)
  {
    const bool loading = k <= n_sub;
    if (k == n_sub + 1 && hold_motion)
    {
      v_load                 = loading_speed();
      largest_loading_speed_ = std::max(largest_loading_speed_, v_load);
      v_ref                  = std::max(v_load, stage.motion_reference);
    }
    if (!loading && hold_motion)
      v_max = free_speed();
    if (!loading && n.residual <= ex.tolerance * std::max(n.scale, 1e-300) &&
        (!hold_motion || v_max <= ex.motion_tolerance * v_ref))
      break;
    // a runaway: after a hold of runaway_hold times the loading's time steps
    // the free dofs still move at least as fast as the loading moved them. A
    // step at rest has slowed by then (the FE² slope's slowest took 400 hold
    // steps of 100-step loadings to reach 0.1); a sliding block only speeds
    // up, and the rest of the hold would only run it further (the stage stops
    // at this step: motion_ratio >= 1, run_stage's stage_stops)
    constexpr unsigned int runaway_hold = 5;
    if (hold_motion && k > n_sub + runaway_hold * n_sub && v_max >= v_ref)
      break;
    if (k > 1)
      for (const auto &cell : tria_.active_cell_iterators())
        if (cell->is_locally_owned())
          for (auto &d : qp_data_.get_data(cell))
            d->point->commit();
    const double l1 =
        loading ? lambda_old + (lambda_new - lambda_old) * k / n_sub : lambda_new;
    // v_{k+1/2} = v_{k-1/2} + dt M^{-1} (r - damping |r| sign v), dt = 1
    for (const auto i : owned_)
    {
      if (zero_constraints_.is_constrained(i))
      {
        du(i) = 0.0;
        continue;
      }
      const double r = rhs_(i), v = velocity_(i);
      const double f = r - ex.damping * std::abs(r) *
                               (v > 0.0   ? 1.0
                                : v < 0.0 ? -1.0
                                          : 0.0);
      du(i) = v + f / mass_(i);
    }
    du.compress(VectorOperation::insert);
    // prescribed increments (none in the hold), hanging nodes
    (loading ? step_constraints_ : zero_constraints_).distribute(du);
    velocity_ = du;
    // External work over the time step (forces at its start): the loads on
    // the free dofs and the reactions f_int at the prescribed ones.
    double w = 0.0;
    for (const auto i : owned_)
      w += (zero_constraints_.is_constrained(i) ? f_int_(i) : f_ext_(i)) * du(i);
    external_work_ += Utilities::MPI::sum(w, comm_);
    owned_solution_.add(1.0, du);
    solution_ = owned_solution_;
    n         = assemble_system(false, zero_constraints_, loads_at(stage, l1));
    ++time_steps;
    if (!n.points_ok || !std::isfinite(n.residual))
      return false;
    if (settings_.solver.verbose && !loading && (k - n_sub) % 50 == 0)
      pcout_ << "    explicit hold " << k - n_sub << "  |r|/scale "
             << n.residual / std::max(n.scale, 1e-300) << "\n";
  }
  // kinetic energy of the free dofs: the prescribed ones move at the loading
  // rate by construction, and their lumped mass is a numerical device
  double ke = 0.0;
  for (const auto i : owned_)
    if (!zero_constraints_.is_constrained(i))
      ke += 0.5 * mass_(i) * velocity_(i) * velocity_(i);
  kinetic_energy_ = Utilities::MPI::sum(ke, comm_);
  residual_ratio  = n.residual / std::max(n.scale, 1e-300);
  if (hold_motion)
  {
    if (v_load == 0.0) // no hold ran (n_hold = 0): the loading's own velocity
    {
      v_load                 = loading_speed();
      largest_loading_speed_ = std::max(largest_loading_speed_, v_load);
      v_ref                  = std::max(v_load, stage.motion_reference);
    }
    motion_ratio = free_speed() / std::max(v_ref, 1e-300);
  }
  else
    motion_ratio = 0.0;
  if (settings_.solver.verbose)
    pcout_ << "    explicit  |r| " << n.residual << "  scale " << n.scale
           << "  time steps " << time_steps << "  kinetic energy " << kinetic_energy_
           << "  external work " << external_work_ << "\n";
  return true;
}

template <int dim>
void Problem<dim>::commit_points(double &failed_share,
                                 double &new_share,
                                 double &max_util)
{
  unsigned int failed = 0, fresh = 0;
  double umax = 0.0;
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
      for (auto &d : qp_data_.get_data(cell))
      {
        d->point->commit();
        const MaterialState st = d->point->state();
        if (st.at_failure)
        {
          ++failed;
          if (!d->was_failed)
            ++fresh;
        }
        d->was_failed = st.at_failure;
        umax          = std::max(umax, st.utilisation);
      }
  const double n = std::max(1u, n_qp_global_);
  failed_share   = Utilities::MPI::sum(failed, comm_) / n;
  new_share      = Utilities::MPI::sum(fresh, comm_) / n;
  max_util       = Utilities::MPI::max(umax, comm_);
}

template <int dim>
void Problem<dim>::revert_points()
{
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
      for (auto &d : qp_data_.get_data(cell))
        d->point->revert();
}

template <int dim>
double Problem<dim>::compute_reaction() const
{
  // the force the footing applies: internal less external force at its dofs.
  // The external force there is the surcharge and the body force that the
  // shape functions of the footing's nodes pick up (the edge node's share of
  // the surcharge on the face beside the footing); a constrained dof never
  // applies it to the soil, so the footing carries it. -f_int alone credited
  // the footing with it (+15 kPa, +40 %, on a footing cell beside a 4.5 m
  // surface cell under 10 kPa; tests/stability/fe2_dem_3d_footing.sh).
  double r = 0.0;
  for (const auto i : footing_dofs_)
    r -= f_int_(i) - f_ext_(i);
  return Utilities::MPI::sum(r, comm_);
}

template <int dim>
bool Problem<dim>::failed_band_reaches_surface() const
{
  if (settings_.footing.half_width <= 0.0)
    return false;
  // Flags per active cell: bit 0 failed, bit 1 connected to the footing.
  std::vector<unsigned char> flag(tria_.n_active_cells(), 0);
  auto touches = [](const auto &cell, auto pred)
  {
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && pred(cell->face(f)->boundary_id()))
        return true;
    return false;
  };
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      bool failed = false;
      for (const auto &d : qp_data_.get_data(cell))
        failed = failed || d->point->state().at_failure;
      unsigned char &fl = flag[cell->active_cell_index()];
      fl                = failed ? 1 : 0;
      if (failed && touches(cell, [](auto id) { return id == 6; }))
        fl |= 2;
    }
  using Iter = typename Triangulation<dim>::active_cell_iterator;
  for (unsigned int pass = 0; pass < 10000; ++pass)
  {
    GridTools::exchange_cell_data_to_ghosts<unsigned char, Triangulation<dim>>(
        tria_,
        [&](const Iter &cell)
        { return std_cxx17::optional<unsigned char>(flag[cell->active_cell_index()]); },
        [&](const Iter &cell, const unsigned char &v)
        { flag[cell->active_cell_index()] = v; });
    bool changed = false;
    for (const auto &cell : tria_.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        unsigned char &fl = flag[cell->active_cell_index()];
        if (fl != 1)
          continue;
        for (const auto f : cell->face_indices())
          if (!cell->at_boundary(f) && cell->neighbor(f)->is_active() &&
              (flag[cell->neighbor(f)->active_cell_index()] & 2))
          {
            fl |= 2;
            changed = true;
            break;
          }
      }
    if (Utilities::MPI::max(changed ? 1 : 0, comm_) == 0)
      break;
  }
  bool reaches    = false;
  const auto &ids = settings_.surface_ids;
  const double hw = settings_.footing.half_width;
  const double x_min =
      hw + (settings_.band_min_distance >= 0.0 ? settings_.band_min_distance : hw);
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned() && (flag[cell->active_cell_index()] & 2) &&
        cell->center()[0] > x_min &&
        touches(cell,
                [&](auto id)
                { return std::find(ids.begin(), ids.end(), id) != ids.end(); }))
      reaches = true;
  return Utilities::MPI::max(reaches ? 1 : 0, comm_) == 1;
}

template <int dim>
double Problem<dim>::balance_initial_state(const double gravity)
{
  if (!system_ready_)
    throw std::logic_error("macro::Problem::balance_initial_state before setup()");
  balanced_ = false;
  Loads loads;
  loads.gravity = gravity;
  const Norms n = assemble_system(false, zero_constraints_, loads);
  revert_points();
  if (!n.points_ok)
    throw std::runtime_error(
        "macro::Problem::balance_initial_state: a material point failed at zero strain");
  balance_.reinit(owned_, comm_);
  balance_  = rhs_;
  balanced_ = true;
  return n.residual;
}

template <int dim>
std::optional<std::string> Problem<dim>::point_failure() const
{
  for (const std::string &f : Utilities::MPI::all_gather(comm_, point_failure_))
    if (!f.empty())
      return f;
  return std::nullopt;
}

template <int dim>
void Problem<dim>::restore(const LA::MPI::Vector &displacement,
                           const unsigned int global_step,
                           const double reaction)
{
  owned_solution_     = displacement;
  committed_          = displacement;
  solution_           = owned_solution_;
  global_step_        = global_step;
  reaction_           = reaction;
  committed_reaction_ = reaction;
}

template <int dim>
typename Problem<dim>::DynamicsState Problem<dim>::dynamics_state() const
{
  DynamicsState d;
  d.velocity.reinit(owned_, relevant_, comm_);
  d.mass.reinit(owned_, relevant_, comm_);
  d.velocity              = velocity_;
  d.mass                  = mass_;
  d.kinetic_energy        = kinetic_energy_;
  d.external_work         = external_work_;
  d.largest_loading_speed = largest_loading_speed_;
  return d;
}

template <int dim>
void Problem<dim>::restore_dynamics(const LA::MPI::Vector &velocity,
                                    const LA::MPI::Vector &mass,
                                    const double kinetic_energy,
                                    const double external_work,
                                    const double largest_loading_speed)
{
  largest_loading_speed_ = largest_loading_speed;
  velocity_              = velocity;
  mass_                  = mass;
  kinetic_energy_        = kinetic_energy;
  external_work_         = external_work;
  restored_mass_         = true;
}

namespace
{
// Plain doubles in a byte buffer (the cell data of repartition()).
void put(std::vector<char> &buf, const double *v, const std::size_t n)
{
  const std::size_t at = buf.size();
  buf.resize(at + n * sizeof(double));
  std::memcpy(buf.data() + at, v, n * sizeof(double));
}
void get(const char *&p, const char *end, double *v, const std::size_t n)
{
  if (p + n * sizeof(double) > end)
    throw std::runtime_error("macro::Problem::repartition: truncated cell data");
  std::memcpy(v, p, n * sizeof(double));
  p += n * sizeof(double);
}
} // namespace

template <int dim>
unsigned int Problem<dim>::repartition(const CellWeight &weight,
                                       const MaterialFactory<dim> &factory)
{
  if (!system_ready_)
    throw std::logic_error("macro::Problem::repartition before setup()");
  const unsigned int n_dofs_cell = fe_->n_dofs_per_cell();
  const unsigned int n_q         = quadrature_.size();
  // Per-cell data: displacement, balance force, explicit velocity and lumped
  // mass at the cell's dofs, then per point was_failed, the length of its
  // saved state and the state.
  LA::MPI::Vector u(owned_, relevant_, comm_), b(owned_, relevant_, comm_);
  u = committed_;
  if (balanced_)
    b = balance_;
  const DynamicsState dyn = dynamics_state();
  std::map<CellId, std::vector<char>> packed;
  std::map<CellId, std::vector<std::shared_ptr<QuadraturePointData>>> kept;
  Vector<double> values(n_dofs_cell);
  std::vector<double> saved;
  for (const auto &cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      std::vector<char> &buf = packed[cell->id()];
      cell->get_dof_values(u, values);
      put(buf, values.data(), n_dofs_cell);
      cell->get_dof_values(b, values);
      put(buf, values.data(), n_dofs_cell);
      for (const LA::MPI::Vector *v : {&dyn.velocity, &dyn.mass})
      {
        cell->get_dof_values(*v, values);
        put(buf, values.data(), n_dofs_cell);
      }
      const auto data = qp_data_.get_data(cell);
      for (unsigned int q = 0; q < n_q; ++q)
      {
        data[q]->point->save(saved);
        const double head[2] = {data[q]->was_failed ? 1.0 : 0.0, double(saved.size())};
        put(buf, head, 2);
        put(buf, saved.data(), saved.size());
      }
      kept[cell->id()] = data;
    }
  qp_data_.clear();

  using TriaCell            = typename Triangulation<dim>::cell_iterator;
  const unsigned int handle = tria_.register_data_attach(
      [&packed](const TriaCell &cell, const typename Triangulation<dim>::CellStatus)
      { return packed.at(cell->id()); },
      /*returns_variable_size_data=*/true);
  {
    boost::signals2::scoped_connection c = tria_.signals.weight.connect(
        [&weight](const TriaCell &cell, const typename Triangulation<dim>::CellStatus)
        { return std::max(1u, weight(cell)); });
    tria_.repartition();
  }
  std::map<CellId, std::vector<char>> received;
  tria_.notify_ready_to_unpack(
      handle,
      [&received](const TriaCell &cell,
                  const typename Triangulation<dim>::CellStatus,
                  const boost::iterator_range<std::vector<char>::const_iterator> &r)
      { received[cell->id()].assign(r.begin(), r.end()); });
  packed.clear();

  setup_system(); // dofs, constraints, matrix, vectors of the new partition
  FEValues<dim> fv(*fe_, quadrature_, update_quadrature_points);
  std::vector<types::global_dof_index> idx(n_dofs_cell);
  std::vector<double> du(n_dofs_cell), db(n_dofs_cell), dv(n_dofs_cell), dm(n_dofs_cell);
  LA::MPI::Vector new_balance(owned_, comm_);
  unsigned int arrived = 0;
  std::string error;
  for (const auto &cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      const auto it = received.find(cell->id());
      if (it == received.end())
      {
        error = "macro::Problem::repartition: no data arrived with a cell";
        break;
      }
      const char *p = it->second.data(), *end = p + it->second.size();
      get(p, end, du.data(), n_dofs_cell);
      get(p, end, db.data(), n_dofs_cell);
      get(p, end, dv.data(), n_dofs_cell);
      get(p, end, dm.data(), n_dofs_cell);
      cell->get_dof_indices(idx);
      for (unsigned int i = 0; i < n_dofs_cell; ++i)
        if (owned_.is_element(idx[i]))
        {
          committed_[idx[i]]  = du[i];
          new_balance[idx[i]] = db[i];
          velocity_[idx[i]]   = dv[i];
          mass_[idx[i]]       = dm[i];
        }
      qp_data_.initialize(cell, n_q);
      const auto data = qp_data_.get_data(cell);
      const auto old  = kept.find(cell->id());
      if (old == kept.end())
      {
        ++arrived;
        fv.reinit(cell);
      }
      for (unsigned int q = 0; q < n_q; ++q)
      {
        double head[2];
        get(p, end, head, 2);
        saved.resize(static_cast<std::size_t>(head[1]));
        get(p, end, saved.data(), saved.size());
        data[q]->was_failed = head[0] != 0.0;
        if (old != kept.end())
          data[q]->point = std::move(old->second[q]->point);
        else
        {
          data[q]->point = factory(fv.quadrature_point(q), reduction_);
          if (!data[q]->point)
            throw std::runtime_error(
                "macro::Problem: the material factory returned no point");
          data[q]->point->load(saved);
        }
      }
    }
  for (const auto &e : Utilities::MPI::all_gather(comm_, error))
    if (!e.empty())
      throw std::runtime_error(e);
  committed_.compress(VectorOperation::insert);
  new_balance.compress(VectorOperation::insert);
  velocity_.compress(VectorOperation::insert);
  mass_.compress(VectorOperation::insert);
  if (balanced_)
  {
    balance_.reinit(owned_, comm_);
    balance_ = new_balance;
  }
  owned_solution_ = committed_;
  solution_       = owned_solution_;
  ++partition_version_;
  return Utilities::MPI::sum(arrived, comm_);
}

template <int dim>
bool Problem<dim>::explicit_load_step(const LoadStage &stage,
                                      const double lambda,
                                      const double step,
                                      unsigned int &its,
                                      double &ratio,
                                      double &motion,
                                      StageResult &res)
{
  // its time steps commit the points: keep the step's start
  std::vector<std::vector<double>> start;
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto &d : qp_data_.get_data(cell))
        d->point->save(start.emplace_back());
  const double lnew = lambda + step;
  if (!explicit_step(stage, lambda, lnew, its, ratio, motion))
  {
    // the points were committed at every time step: no step to cut
    // how far the state ran within the failed step: a point that fails
    // while the displacement runs away marks a collapse (docs/fe2.md)
    const double u_committed = committed_.linfty_norm();
    const double u_failed    = owned_solution_.linfty_norm();
    std::ostringstream os;
    os << "explicit dynamics: a point could not be evaluated at load factor " << lnew
       << " after " << its << " time steps of the step from " << lambda << " ("
       << point_failure().value_or("no point failed: the residual was not finite")
       << "); the largest displacement component went from " << u_committed << " m to "
       << u_failed << " m in that step";
    res.message              = os.str();
    const unsigned int n_sub = std::max(1u, settings_.solver.explicit_dynamics.substeps);
    res.failed_attempt_load_factor =
        lambda + step * std::min(its, n_sub) / static_cast<double>(n_sub);
    res.failed_attempt_displacement = u_failed;
    // back to the last converged step: the outputs and the checkpoint
    // written after the stage are of a state in equilibrium
    std::size_t k = 0;
    for (const auto &cell : tria_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (auto &d : qp_data_.get_data(cell))
          d->point->load(start[k++]);
    owned_solution_ = committed_;
    solution_       = owned_solution_;
    velocity_       = 0.0;
    reaction_       = committed_reaction_;
    return false;
  }
  return true;
}

template <int dim>
StepInfo Problem<dim>::commit_step(const LoadStage &stage,
                                   const double lnew,
                                   const unsigned int its,
                                   const bool at_floor,
                                   const double ratio,
                                   const double motion,
                                   const unsigned int cuts,
                                   StageResult &res)
{
  committed_ = owned_solution_;
  StepInfo info;
  commit_points(info.failed_share, info.new_failed_share, info.max_utilisation);
  reaction_           = compute_reaction();
  committed_reaction_ = reaction_;
  ++res.steps;
  ++global_step_;
  res.newton_iterations += its;
  res.limit_load_factor = lnew;

  info.stage             = stage.name;
  info.step              = res.steps;
  info.global_step       = global_step_;
  info.load_factor       = lnew;
  info.gravity           = eval(stage.gravity, lnew, 0.0);
  info.settlement        = eval(stage.settlement, lnew, 0.0);
  info.reaction          = reaction_;
  info.pressure          = footing_area_ > 0.0 ? reaction_ / footing_area_ : 0.0;
  info.newton_iterations = its;
  info.at_noise_floor    = at_floor;
  info.residual_ratio    = ratio;
  info.cuts              = cuts;
  info.band_to_surface   = failed_band_reaches_surface();
  info.max_displacement  = committed_.linfty_norm();
  info.motion_ratio      = motion;
  if (settings_.solver.strategy == SolutionStrategy::explicit_dynamics)
    info.kinetic_energy_ratio =
        external_work_ > 0.0 ? kinetic_energy_ / external_work_ : 0.0;
  info.wall_time = wall_.wall_time();
  return info;
}

template <int dim>
bool Problem<dim>::stage_stops(const LoadStage &stage,
                               const bool peak,
                               const unsigned int its,
                               const double motion,
                               const double lambda,
                               StageResult &res)
{
  // a load-controlled stage whose hold ran out with the free dofs still
  // moving at least as fast as the loading moved them has no equilibrium
  // at this load: a mechanism slides (the step stays in the curve, so the
  // rate rule of the failure detection finds the collapse before it)
  const double motion_tol = settings_.solver.explicit_dynamics.motion_tolerance;
  if (settings_.solver.strategy == SolutionStrategy::explicit_dynamics &&
      motion_tol > 0.0 && stage.limit == LimitMode::non_convergence && motion >= 1.0)
  {
    res.limit_detected = true;
    res.did_not_rest   = true;
    std::ostringstream os;
    os << "explicit dynamics: no rest at load factor " << lambda << " within " << its
       << " time steps: the largest velocity was " << motion
       << " times the loading's at the end of the hold (Macro/Explicit motion "
          "tolerance "
       << motion_tol << ")";
    res.message = os.str();
    return true;
  }
  if (peak)
  {
    res.limit_detected = true;
    std::ostringstream os;
    if (stage.control.peak_window > 0.0)
      os << "peak load: no larger reaction over " << stage.control.peak_window
         << " m of settlement since its peak at " << stage_state_.peak_settlement << " m";
    else
      os << "peak load: the reaction rose by less than " << stage.control.plateau_ratio
         << " of the initial rate in two consecutive steps";
    res.message = os.str();
    return true;
  }
  return false;
}

template <int dim>
bool Problem<dim>::update_peak(const LoadStage &stage,
                               const StepInfo &info,
                               const double step)
{
  StageState &ss         = stage_state_;
  const StepControl &ctl = stage.control;
  if (reaction_ > ss.result.peak_reaction)
  {
    ss.result.peak_reaction = reaction_;
    ss.result.peak_pressure = info.pressure;
    ss.peak_settlement      = info.settlement;
  }
  bool peak = false;
  if (stage.limit == LimitMode::peak_load && ctl.peak_window > 0.0)
    peak = info.settlement - ss.peak_settlement >= ctl.peak_window;
  else if (stage.limit == LimitMode::peak_load)
  {
    const double rate = (reaction_ - ss.previous_reaction) / step;
    if (ss.first_rate < 0.0)
      ss.first_rate = std::max(rate, 0.0);
    else if (rate < ctl.plateau_ratio * ss.first_rate)
      ++ss.plateau;
    else
      ss.plateau = 0;
    peak = ss.plateau >= 2;
  }
  ss.previous_reaction = reaction_;
  return peak;
}

template <int dim>
StageResult Problem<dim>::run_stage(const LoadStage &stage,
                                    const StepCallback &callback,
                                    const StageState *resume)
{
  if (!system_ready_)
    throw std::logic_error("macro::Problem::run_stage before setup()");
  const StepControl &ctl = stage.control;
  StageState &ss         = stage_state_;
  if (resume)
    ss = *resume;
  else
  {
    ss                      = StageState();
    ss.step                 = ctl.initial_step;
    ss.previous_reaction    = committed_reaction_;
    ss.result.peak_reaction = committed_reaction_;
  }
  if (ss.finished)
    return ss.result;
  // explicit dynamics: the stage's lumped mass only grows; a stage resumed
  // from a checkpoint continues with the mass it had
  if (!(resume && restored_mass_))
    mass_ = 0.0;
  restored_mass_    = false;
  StageResult &res  = ss.result;
  double &lambda    = ss.lambda;
  double &dl        = ss.step;
  unsigned int cuts = 0;
  while (lambda < stage.end - 1e-12 * std::max(1.0, std::abs(stage.end)))
  {
    if (res.steps >= ctl.max_steps)
    {
      res.message = "maximum number of steps reached";
      break;
    }
    // a remainder of less than 1 % of a step joins this step: a step of
    // round-off length (a step of 0.033333 ends 1e-5 short of the end) would
    // only re-solve the carried out-of-balance of IMPL-EX or shake explicit
    // dynamics, and put a spurious last row into the curve
    const double rest               = stage.end - lambda;
    const double step               = rest < 1.01 * dl ? rest : dl;
    const double lnew               = lambda + step;
    unsigned int its                = 0;
    bool at_floor                   = false;
    double ratio                    = 0.0;
    double motion                   = 0.0;
    const SolutionStrategy strategy = settings_.solver.strategy;
    bool converged                  = false;
    if (strategy == SolutionStrategy::impl_ex)
    {
      converged = impl_ex_step(stage, lambda, lnew, its, ratio);
    }
    else if (strategy == SolutionStrategy::explicit_dynamics)
    {
      converged = explicit_load_step(stage, lambda, step, its, ratio, motion, res);
      if (!converged)
        break; // undone: the state is the last converged step's
    }
    else
      converged = solve_step(stage, lambda, lnew, its, at_floor, ratio);
    if (!converged)
    {
      revert_points();
      owned_solution_ = committed_;
      solution_       = owned_solution_;
      ++cuts;
      ++res.cuts;
      dl *= ctl.cut;
      if (dl < ctl.min_step)
      {
        std::ostringstream os;
        os << "no equilibrium at load factor " << lnew << " with the minimum step "
           << ctl.min_step;
        // the point that refused the last trial, on whichever rank it lives
        // (collective: every rank cuts the same step)
        if (const auto why = point_failure())
          os << " (a point could not be evaluated: " << *why << ")";
        res.message        = os.str();
        res.limit_detected = stage.limit != LimitMode::none;
        break;
      }
      continue;
    }
    StepInfo info = commit_step(stage, lnew, its, at_floor, ratio, motion, cuts, res);
    lambda        = lnew;
    cuts          = 0;
    // the controller before the callback, so that stage_state() there is
    // the state a resumed loop continues from
    const bool peak = update_peak(stage, info, step);
    // explicit dynamics keeps its load step: it sets the loading rate
    if (strategy != SolutionStrategy::explicit_dynamics)
    {
      if (its <= ctl.fast_iterations)
        dl = std::min(dl * ctl.growth, ctl.max_step);
      if (info.new_failed_share > ctl.max_new_failure_share)
        dl = std::max(dl * ctl.cut, ctl.min_step);
    }
    if (callback)
      callback(info);
    if (stage_stops(stage, peak, its, motion, lambda, res))
      break;
  }
  if (lambda >= stage.end - 1e-12 * std::max(1.0, std::abs(stage.end)))
  {
    res.reached_end = true;
    if (res.message.empty())
      res.message = "end of stage reached";
  }
  ss.finished = true;
  if (stage.limit == LimitMode::none && !res.reached_end)
    throw std::runtime_error("macro::Problem: stage \"" + stage.name +
                             "\" failed: " + res.message);
  return res;
}

template <int dim>
double Problem<dim>::factor_of_safety(
    const MaterialFactory<dim> &factory,
    const LoadStage &gravity_stage,
    double f_low,
    double f_high,
    const double tolerance,
    const std::function<void(double, bool, const StageResult &)> &report)
{
  LoadStage st = gravity_stage;
  st.limit     = LimitMode::non_convergence;
  auto stable  = [&](const double f)
  {
    setup(factory, f);
    const StageResult r = run_stage(st);
    if (report)
      report(f, r.reached_end, r);
    return r.reached_end;
  };
  if (!stable(f_low))
    return f_low; // unstable even at the lower bound: report it as such
  if (stable(f_high))
    return f_high;
  while (f_high - f_low > tolerance)
  {
    const double f               = 0.5 * (f_low + f_high);
    (stable(f) ? f_low : f_high) = f;
  }
  // Leave the state of the last stable factor.
  setup(factory, f_low);
  run_stage(st);
  return f_low;
}

template <int dim>
SymmetricTensor<2, 3> Problem<dim>::mean_stress() const
{
  FEValues<dim> fv(*fe_, quadrature_, update_JxW_values);
  SymmetricTensor<2, 3> s;
  double vol = 0.0;
  for (const auto &cell : tria_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fv.reinit(cell);
      const auto data = qp_data_.get_data(cell);
      for (unsigned int q = 0; q < quadrature_.size(); ++q)
      {
        const MaterialState st = data[q]->point->state();
        s += fv.JxW(q) *
             (st.effective_stress + st.suction_stress * unit_symmetric_tensor<3>());
        vol += fv.JxW(q);
      }
    }
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      s[i][j] = Utilities::MPI::sum(s[i][j], comm_);
  return s / Utilities::MPI::sum(vol, comm_);
}

template <int dim>
void Problem<dim>::output_results(const std::string &directory,
                                  const std::string &basename,
                                  const unsigned int index,
                                  const double time)
{
  TimerOutput::Scope t(timer_, "output");
  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler_);
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
      dim, DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(solution_,
                           std::vector<std::string>(dim, "displacement"),
                           DataOut<dim>::type_dof_data,
                           interp);

  // Cell averages of the quadrature-point states, compression positive.
  const char *comp[6][2]       = {{"xx", nullptr},
                                  {"yy", nullptr},
                                  {"zz", nullptr},
                                  {"xy", nullptr},
                                  {"xz", nullptr},
                                  {"yz", nullptr}};
  const unsigned int idx[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  const unsigned int n_comp    = dim == 2 ? 4 : 6;
  const unsigned int n_cells   = tria_.n_active_cells();
  std::vector<Vector<float>> total(n_comp, Vector<float>(n_cells)),
      effective(n_comp, Vector<float>(n_cells));
  Vector<float> ps(n_cells), suction(n_cells), util(n_cells), failed(n_cells),
      pmult(n_cells), p_eff(n_cells), q_dev(n_cells), rank(n_cells), eps_q(n_cells);
  // the shear band: equivalent deviatoric strain sqrt(2/3) |dev eps| of the
  // displacement (total since the start; a band where it concentrates)
  FEValues<dim> fv(*fe_, quadrature_, update_gradients);
  const FEValuesExtractors::Vector disp(0);
  std::vector<SymmetricTensor<2, dim>> eps(quadrature_.size());
  const float my_rank     = Utilities::MPI::this_mpi_process(comm_);
  const auto &extra_names = settings_.point_field_names;
  std::vector<Vector<float>> extra(extra_names.size(), Vector<float>(n_cells));
  std::vector<double> values;
  for (const auto &cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      const unsigned int c = cell->active_cell_index();
      const auto data      = qp_data_.get_data(cell);
      const double w       = 1.0 / data.size();
      fv.reinit(cell);
      fv[disp].get_function_symmetric_gradients(solution_, eps);
      for (const auto &e : eps)
        eps_q[c] += std::sqrt(2.0 / 3.0) * deviator(to_3d<dim>(e)).norm() / eps.size();
      for (const auto &d : data)
      {
        const MaterialState st = d->point->state();
        const Stress3 sig =
            st.effective_stress + st.suction_stress * unit_symmetric_tensor<3>();
        for (unsigned int k = 0; k < n_comp; ++k)
        {
          total[k][c] -= w * sig[idx[k][0]][idx[k][1]];
          effective[k][c] -= w * st.effective_stress[idx[k][0]][idx[k][1]];
        }
        ps[c] += w * st.suction_stress;
        suction[c] += w * st.suction;
        util[c] = std::max<float>(util[c], st.utilisation);
        failed[c] += w * (st.at_failure ? 1.0 : 0.0);
        pmult[c] += w * st.plastic_multiplier;
        p_eff[c] -= w * trace(st.effective_stress) / 3.0;
        q_dev[c] += w * std::sqrt(1.5) * deviator(st.effective_stress).norm();
        if (!extra.empty())
        {
          d->point->output_fields(values);
          for (unsigned int k = 0; k < extra.size() && k < values.size(); ++k)
            extra[k][c] += w * values[k];
        }
      }
      rank[c] = my_rank;
    }
  for (unsigned int k = 0; k < n_comp; ++k)
  {
    data_out.add_data_vector(total[k], std::string("total_stress_") + comp[k][0]);
    data_out.add_data_vector(effective[k], std::string("effective_stress_") + comp[k][0]);
  }
  data_out.add_data_vector(ps, "suction_stress");
  data_out.add_data_vector(suction, "suction");
  data_out.add_data_vector(util, "mc_utilisation");
  data_out.add_data_vector(failed, "failed_points");
  data_out.add_data_vector(eps_q, "deviatoric_strain");
  data_out.add_data_vector(pmult, "plastic_multiplier");
  data_out.add_data_vector(p_eff, "mean_effective_stress");
  data_out.add_data_vector(q_dev, "deviatoric_stress");
  data_out.add_data_vector(rank, "mpi_rank");
  for (unsigned int k = 0; k < extra.size(); ++k)
    data_out.add_data_vector(extra[k], extra_names[k]);
  data_out.build_patches(settings_.solver.fe_degree);

  // Every file goes to a temporary name and is renamed when complete: the
  // pieces first (one per rank), then the .pvtu and the .pvd that point to them.
  const unsigned int this_rank = Utilities::MPI::this_mpi_process(comm_);
  const unsigned int n_ranks   = Utilities::MPI::n_mpi_processes(comm_);
  const std::string stem       = basename + "_" + Utilities::int_to_string(index, 4);
  auto piece                   = [&](const unsigned int r)
  {
    return stem + "." + Utilities::int_to_string(r, Utilities::needed_digits(n_ranks)) +
           ".vtu";
  };
  std::string error;
  try
  {
    write_file_atomically(directory + "/" + piece(this_rank),
                          [&](std::ostream &out) { data_out.write_vtu(out); });
  }
  catch (const std::exception &e)
  {
    error = e.what();
  }
  for (const auto &e : Utilities::MPI::all_gather(comm_, error))
    if (!e.empty())
      throw std::runtime_error("macro::Problem::output_results: " + e);
  const std::string pvtu = stem + ".pvtu";
  pvd_records_.emplace_back(time, pvtu);
  if (this_rank == 0)
  {
    std::vector<std::string> pieces;
    for (unsigned int r = 0; r < n_ranks; ++r)
      pieces.push_back(piece(r));
    try
    {
      write_file_atomically(directory + "/" + pvtu,
                            [&](std::ostream &out)
                            { data_out.write_pvtu_record(out, pieces); });
      write_file_atomically(directory + "/" + basename + ".pvd",
                            [&](std::ostream &out)
                            { DataOutBase::write_pvd_record(out, pvd_records_); });
    }
    catch (const std::exception &e)
    {
      error = e.what();
    }
  }
  error = Utilities::MPI::broadcast(comm_, error, 0);
  if (!error.empty())
    throw std::runtime_error("macro::Problem::output_results: " + error);
}

template class Problem<2>;
template class Problem<3>;
} // namespace macro
