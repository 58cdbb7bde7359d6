// The water phase fraction alpha_1 of the free surface (seed eq. 3): conservative, bounded VOF.
#pragma once

#include <deal.II/base/types.h>

#include <vofdem/core/physics.h>
#include <vofdem/fluid/phase_fields.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
  template <typename Number>
  class Vector;
} // namespace dealii

namespace vofdem
{
  template <int dim>
  class FluidSolver;

  /**
   * `subsection VOF`: alpha_1 as a cell average (one value per cell, a finite volume
   * field on the fluid mesh) transported in the conservative form of eq. 3,
   *
   *   d(alpha_f alpha_1)/dt + div(alpha_f alpha_1 u) + div(alpha_f alpha_1 (1 - alpha_1) u_c) = 0,
   *
   * with face fluxes of the velocity (of the fluid, or a prescribed function) that are first
   * made to satisfy discrete continuity cell by cell (a graph-Laplacian correction, solved
   * with CG-AMG), then an upwind low-order flux plus a limited (Zalesak FCT) central and
   * compression flux. The update is exactly flux-conservative, and bounded in [0, 1] for a
   * Courant number below 1 (doc/models.md, "Free surface"). It gives the mixture density
   * and viscosity to the fluid through a CoefficientSource. With the CFD-DEM coupling in the
   * scene, alpha_f is the coupling's field (FluidFractionSource), and alpha_1 gives the
   * coupling the mixture at the grains (MixtureSource).
   */
  template <int dim>
  class PhaseFraction : public Physics<dim>, public MixtureSource<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** `Phase fraction` of the water entering through a boundary. */
    static void
    declare_boundary_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    PhaseFraction(const SimulationContext<dim> &context);

    ~PhaseFraction() override;

    void
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override
    {
      return "phase fraction";
    }

    void
    setup_dofs() override;

    void
    set_initial_conditions() override;

    double
    maximum_time_step() const override;

    std::vector<Stage>
    stages() const override
    {
      return {Stage::free_surface};
    }

    /** alpha_1 from time.time - time.dt to time.time (eq. 3). */
    void
    advance(const Stage stage) override;

    /** attach_fluid() to the scene's fluid, if it has one. */
    void
    connect() override;

    void
    prepare_for_mesh_change() override;

    void
    finish_mesh_change() override;

    void
    prepare_for_serialization() override;

    void
    deserialize() override;

    std::string
    save_state() const override;

    void
    load_state(const std::string &state) override;

    void
    add_statistics(Statistics &statistics) override;

    void
    add_data_vectors(dealii::DataOut<dim, dim> &data_out) const override;

    dealii::types::global_dof_index
    n_dofs() const override;

    /** Transport with the fluid's velocity and hand it the mixture density and viscosity. */
    void
    attach_fluid(FluidSolver<dim> &fluid);

    /**
     * 1 on the cells within `band` cells (face neighbours, repeated) of a cell holding the
     * interface (1e-3 < alpha_1 < 1 - 1e-3, or a jump of more than 0.5 to a neighbour),
     * 0 elsewhere; locally owned entries.
     */
    void
    interface_band(const unsigned int band, dealii::Vector<float> &indicator) const;

    /** alpha_1 by active cell index (owned and ghost cells). */
    const std::vector<double> &
    cell_phase_fraction() const override;

    typename MixtureSource<dim>::Phases
    phases() const override;


    // What the free-surface postprocessors measure (source/postprocess/). Ask before
    // setup_dofs() (Postprocessor::connect()): the data of each mesh are built with it.

    /** Prepare bubble_metrics() (the Q1 projection alpha~ of alpha_1 on each mesh). */
    void
    measure_bubble();

    /** Prepare front_position() along the boundary `boundary`. */
    void
    measure_front(const dealii::types::boundary_id boundary);

    /** Prepare surface_elevations() along vertical lines at the horizontal coordinates
        `lines` (x; `x, y` in 3D); `entry` names them in the InputError of a line that
        passes no cell of the mesh. */
    void
    measure_surface_elevation(const std::vector<std::array<double, 2>> &lines,
                              const std::string                        &entry);

    /** The air region (alpha_1 < 1). */
    struct BubbleMetrics
    {
      /** int (1 - alpha_1) (m^2 in 2D, m^3 in 3D). */
      double area = 0;
      /** Its centre's last coordinate, and the mean of the last velocity component there. */
      double center_y = 0, rise_velocity = 0;
      /** The perimeter of the circle (sphere) of equal area over the perimeter: in 2D the
          length of the 0.5 contour of alpha~, in 3D int |grad alpha~|. */
      double circularity = 0;
    };

    /** Collective; after measure_bubble(). */
    BubbleMetrics
    bubble_metrics();

    /** Collective: the alpha_1 = 0.5 crossing farthest in +x between the cells along the
        boundary of measure_front() (interpolated between cell centres), or
        -std::numeric_limits<double>::max() if there is none. */
    double
    front_position() const;

    /** Collective: on each line of measure_surface_elevation(), the highest alpha_1 = 0.5
        crossing with water below (interpolated between the centres of the cells the line
        passes); a column all of water gives its highest centre, one without water its
        lowest. */
    std::vector<double>
    surface_elevations() const;

  private:
    struct Data;
    SimulationContext<dim> context;
    std::unique_ptr<Data>  data;
  };
} // namespace vofdem
