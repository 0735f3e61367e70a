#pragma once
// The shear-cell engine: disks between two rough plates, periodic in x, advanced by
// velocity Verlet (docs/physics.md, "Time integration"). It owns the state and the
// one loop over contacts; the contact law is the scene's (contact_laws.hpp), the
// neighbour search NeighborList. No I/O here: the protocol and the writers read `state`.
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "contact_kinematics.hpp"
#include "dissipation_budget.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "periodic_cell.hpp"
#include "scene.hpp"

namespace gouge::dem {

// The run left the range where the numerics can be trusted.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The plates' walls. Plate disks are held to their wall by f_b = kn δ + γn m v_n
// (paper, section "Particle-Based Model"), bilaterally, so they stay attached.
struct Walls {
  double bottom_y = 0;  // fixed
  double top_y = 0;
  double top_velocity = 0;  // vertical
  double top_force = 0;     // Σ f_b of the top plate's disks on the wall (upward > 0)
  double top_mass = 1;
  double load = 0;            // p0 L, pushing the top wall down
  double drive_velocity = 0;  // the plates move at -drive (bottom) and +drive (top)

  double gap() const { return top_y - bottom_y; }
};

// Cumulative quantities since the start of the run, updated every step.
struct Totals {
  double frictional_dissipation = 0;  // Σ_steps Σ_c kt Δx_t · slip   (paper Eq. power × dt)
  double viscous_dissipation = 0;     // contact, body and plate-coupling damping
  double drive_work = 0;              // work of the plates' horizontal drive
  double shear_strain = 0;            // ∫ 2 v_drive / gap dt
  double plate_offset = 0;            // ∫ 2 v_drive dt: top plate relative to the bottom one
  double time = 0;
  std::int64_t steps = 0;
  // Last, so that the fields above keep their places (and the compiler its arithmetic).
  double rolling_dissipation = 0;  // Σ_steps Σ_c plastic work of the rolling limit (rolling_resistance_law.hpp)
};

// Forces of the gouge on the top plate's disks, summed over the steps since the
// last reset: the sampler divides by `steps` to get interval means.
struct PlateForceSums {
  double tangential = 0;  // -Σ f_x: resists the top plate's motion to +x
  double normal = 0;      //  Σ f_y: pushes the top plate up
  std::int64_t steps = 0;
};

struct ContactRecord {
  std::uint32_t i, j;
  double normal_force, tangential_force, tangential_displacement;
  bool sliding;
  ContactKinematics kinematics;  // filled when the scene's contact kinematics are on
  double moment;                 // M, the law's contact moment on i (-M on j; 0 without one)
};

// What a recorded step measured in its contact loop.
struct ContactStatistics {
  double elastic_energy = 0;   // contacts (the law's springs) and plate couplings
  std::size_t contacts = 0;    // all touching pairs
  std::size_t free_free = 0;   // between two free disks
  std::size_t free_plate = 0;  // between a free and a plate disk
  std::size_t sliding = 0;
  // Contact kinematics (when on): sums over contacts of |V_roll|, |V_dis|, |V_slid|,
  // |V_rb|, and the number of antithetic couples.
  double abs_rolling = 0, abs_dislocation = 0, abs_sliding = 0, abs_rigid_body = 0;
  std::size_t antithetic = 0;
};

enum class Recording { none, statistics, contacts };

struct CellState {
  Particles particles;
  Walls walls;
  NeighborList list;
  Totals totals;
  PlateForceSums plate_sums;
  DissipationBudget budget;   // with Output/Dissipation budget on
  double body_viscosity = 0;  // γ in force now (preparation may use another value)
};

class ShearCell {
 public:
  ShearCell(const SceneParameters& scene, CellState state);

  // One velocity-Verlet step. With Recording::statistics the contact loop also fills
  // statistics(), with Recording::contacts it also lists every contact.
  void step(Recording recording = Recording::none);
  // `steps` steps, the last one recorded as `last_recording` says: the same bit for bit
  // as as many calls of step(), in one parallel region, with each step's closing half
  // kick, the next step's opening half kick and its drift done chunk by chunk in the
  // force pass, while the chunk is in the cache (docs/performance.md, "Several steps at
  // once"). If a step before the last fails (InstabilityError from its forces), the
  // free disks have had their next half kick and drift, and their stored forces are an
  // earlier step's; the diagnosis is that of the failing step.
  void advance(std::int64_t steps, Recording last_recording = Recording::none);

  // The force half of a step: forces for the current positions and (half-step)
  // velocities. It advances each contact's history (the law's; Δx_t by v_t dt) and adds the
  // step's dissipation and drive work to the totals, so it is called once per step;
  // before the first step it gives the initial forces. A change of the plates' drive
  // or of the body viscosity acts from the next force evaluation on.
  void compute_forces(Recording recording = Recording::none);

  void set_drive_velocity(double v);
  void set_body_viscosity(double gamma) { state_.body_viscosity = gamma; }
  // The contacts' Coulomb coefficient from the next force evaluation on (the protocol's
  // preparation friction). The tangential history is kept; a law without friction keeps none.
  void set_friction(double mu) { scene_.material.contact.friction = mu; }
  // Threads that share a step (OpenMP). The result is the same bit for bit for every
  // count: the work is split in fixed chunks and summed in a fixed order.
  void set_threads(int threads) {
    threads_ = threads < 1 ? 1 : threads;
    prepare_pair_arrays();  // the ring of pair forces is for one thread only
  }
  int threads() const { return threads_; }

  // Kinetic energy of everything that moves: free and plate disks and the top wall.
  double kinetic_energy() const;
  // Of the free disks alone (the relaxation criterion).
  double free_kinetic_energy() const;
  // Potential of the load: -work done by p0 L, relative to top wall height y_ref.
  double load_work(double top_y_ref) const { return -state_.walls.load * (state_.walls.top_y - top_y_ref); }
  double solid_area() const;
  // Bytes held by the state, the neighbour list with its history, and the engine's
  // per-disk and per-pair work arrays (vector capacities).
  std::size_t memory_bytes() const;
  // Slots of the ring of pair forces on one thread (docs/performance.md).
  std::size_t pair_ring_size() const { return ring_size_; }

  const ContactStatistics& statistics() const { return statistics_; }
  const std::vector<ContactRecord>& contacts() const { return contacts_; }
  // Per disk, the mean Cosserat rotation over its contacts (W_ij for i, W_ji for j) at
  // the last step that listed contacts with kinematics on; 0 for a disk without contacts.
  const std::vector<double>& mean_cosserat_rotation() const { return mean_cosserat_; }

  // Disks are shared among threads in chunks of this many, and pairs by the rows of
  // a chunk's disks (the chunks are the same for every number of threads).
  static constexpr std::size_t disk_chunk = 64;

  const CellState& state() const { return state_; }
  CellState& state() { return state_; }
  const SceneParameters& scene() const { return scene_; }
  const PeriodicCell& cell() const { return cell_; }

 private:
  // The force evaluation in passes (docs/performance.md, "The force passes"): the pair
  // pass computes every listed pair's force without touching the disks' force arrays,
  // the gather pass sums them per disk in pair order, the observation pass measures
  // recorded steps. Sums over pairs are taken per fixed chunk and added in chunk order,
  // so no total depends on how the work is shared.
  struct PairSums {
    double friction = 0, rolling = 0, viscous_power = 0;
    int overlap_exceeded = 0;
    double worst_overlap = 0;  // when exceeded: the worst pair of the chunk's rows
    std::uint32_t worst_i = 0, worst_j = 0;
  };
  // Where a gather puts the forces of a run of disks and the kicks read them, at index
  // disk - `first`: the disks' own arrays, or a buffer of one chunk when the forces are
  // used at once and need not be kept (every step of advance() but its last, which saves
  // their round trip to memory in a large cell).
  struct ForceSpan {
    double* fx;
    double* fy;
    double* torque;
    std::size_t first;
  };
  ForceSpan stored_forces(std::size_t first) {
    auto& p = state_.particles;
    return {p.fx.data() + first, p.fy.data() + first, p.torque.data() + first, first};
  }
  // The pair pass of the scene's law (contact_laws.hpp) over pairs [begin, end): with
  // History the law's history is read and written (a law without friction has none).
  template <class Law, bool Rotation, bool History>
  PairSums pair_pass(std::size_t begin, std::size_t end);
  template <class Law>
  PairSums pairs_with(std::size_t begin, std::size_t end, bool history);
  template <bool Rotation, bool Plates>
  void gather_pass(std::size_t begin, std::size_t end, double body_viscosity, ForceSpan out);
  // Called before the pair pass, so that the lists' history is still that before the step.
  void observe_contacts(bool list_contacts);
  template <class Law>
  void observe_contacts_with(bool list_contacts);
  void find_worst_overlap(std::size_t chunk);  // into pair_sums_[chunk]
  // The dissipation budget of the coming force evaluation, from the state the pair pass
  // will read (dissipation_budget.cpp); serial, before the pair pass.
  void accumulate_budget();
  template <class Law>
  void accumulate_budget_with();
  // The budget's springs and sampled power at a recorded step, before its pair pass.
  template <class Law>
  void observe_budget_with();
  // The estimator's memory from the list's current history and time (at construction).
  void start_budget_memory();
  [[noreturn]] void report_overlap() const;
  // The parts of a step (shear_cell.cpp): shared loops, then their serial rest.
  // With Closing the closing half kick of force evaluation `pass`, with Opening the
  // opening half kick of evaluation pass + 1 and the drift; both only for a chunk of
  // free disks.
  // The free disks' forces are read from `forces` (which starts at the chunk's first disk).
  template <bool Closing, bool Opening>
  void sweep_chunk(std::size_t chunk, std::uint64_t pass, ForceSpan forces);
  // For force evaluation number `pass` (the opening kick uses the forces of pass - 1).
  void kick_and_drift(std::uint64_t pass);  // of the calling thread's run
  void kick_and_drift_chunk(std::size_t chunk, std::uint64_t pass);
  void finish_kick(const std::vector<double>& body_sums);
  // The serial part after the drift (wall, clock, list; observation when recorded):
  // by one thread with a barrier when the list is rebuilt or the step is recorded,
  // else by the last thread alone. A rebuild's rows are shared by every thread. Errors
  // go to `error`; `closing_too` first adds the previous step's closing kick (advance()).
  void after_drift(Recording recording, std::uint64_t pass, bool closing_too, std::exception_ptr& error);
  void finish_drift();                    // the top wall and the clock
  void start_rebuild();                   // NeighborList::start_build, with the diagnosis of a non-finite state
  void choose_skins(std::int64_t steps);  // δ and the extra skins, for a list that lasted `steps`
  // The pair pass and the gather (followed by the closing half kick of each chunk when
  // `kick`, and by the next step's opening half kick and drift when `next` too), for
  // force evaluation number `pass`.
  void force_passes(bool kick, bool next, std::uint64_t pass);
  void wait_for_pairs(std::size_t chunk, std::uint64_t pass) const;  // until pair_done_[chunk] is `pass`
  // With `kick_plates_too` the closing half kick of the top plate (the bottom plate has
  // had it in bottom_plate()).
  void finish_forces(Recording recording, bool kick_plates_too, std::uint64_t pass);
  // The bottom plate's disks, by the thread whose run starts at chunk 0 (bottom_owner()):
  // its rows hold their pairs and read their positions, so their data stays in that
  // core's cache. The gather, the wall coupling and the sums finish_forces adds, the
  // closing half kick with `kick`, and with `next` the opening half kick and drift of
  // evaluation pass + 1; then bottom_done_ is `pass`.
  void bottom_plate(bool kick, bool next, std::uint64_t pass);
  void drift_bottom_plate(std::uint64_t pass);  // the opening half kick and drift of evaluation `pass`
  // The opening half kick and drift of plate disks [begin, end); true when one moved too far.
  bool kick_and_drift_plates(std::size_t begin, std::size_t end);
  bool bottom_owner() const;                             // within the enclosing parallel region
  void kick_plates(std::size_t begin, std::size_t end);  // vertical half kick of plate disks [begin, end)
  // After a build or a change of the thread count: the per-pair arrays (the ring's size
  // from the rows each chunk's gather reads) and first_row_chunk_.
  void prepare_pair_arrays();
  std::size_t chunk_count() const { return (state_.particles.size() + disk_chunk - 1) / disk_chunk; }
  struct ChunkRange {
    std::size_t begin, end;
  };
  // The contiguous run of chunks of the calling thread (of the one `ahead` of it) within
  // the enclosing parallel region (all of them outside one; empty past the last thread).
  ChunkRange thread_chunks(int ahead = 0) const;
  double disk_kinetic_energy(std::size_t end) const;  // disks [0, end)

  SceneParameters scene_;
  PeriodicCell cell_;
  CellState state_;
  ContactStatistics statistics_;
  std::vector<ContactRecord> contacts_;
  std::vector<double> mean_cosserat_;
  std::vector<double> inv_mass_, inv_inertia_;  // of state_.particles, fixed for a run
  std::vector<std::uint32_t> contact_count_;
  std::vector<double> displacement_, ranked_;  // choose_skins()'s, per disk
  // The pair forces: on i (fx, fy), and the torques on i and j. Pair k is in slot
  // k & ring_mask_. On one thread the arrays are a ring that holds the pairs a gather can
  // still need, so they stay in the cache; on several they hold every pair.
  std::vector<double> pair_fx_, pair_fy_, pair_torque_i_, pair_torque_j_;
  std::size_t ring_size_ = 1;  // a power of two, the same for every thread count
  std::size_t ring_mask_ = 0;  // ring_size_ - 1 on one thread, all ones on several
  // The pairs with a plate disk, which is gathered after every pair, at slot k (the
  // other slots are not written).
  std::vector<double> plate_fx_, plate_fy_, plate_torque_;
  double plate_elastic_ = 0;  // of the last force evaluation
  double maximum_skin_ = 0;   // of the adaptive skin: the scene's, or largest_skin() of the cell
  int threads_ = 1;
  // Per chunk of disks: the body-viscosity work of the opening and the closing kick,
  // twice, by the parity of the force evaluation: in advance() the serial part reads
  // one step's sums while the force pass writes the next one's.
  std::vector<double> opening_sums_[2], closing_sums_[2];
  std::vector<PairSums> pair_sums_;  // per chunk of pairs
  // Per chunk of disks, and last for the bottom plate: some disk moved too far; by parity
  // of the evaluation, like the sums.
  std::vector<char> moved_[2];
  // Per chunk, the lowest chunk whose rows hold a pair of one of its disks (a pair
  // (i, d) lies in the row of i < d, so it is at most the chunk itself).
  std::vector<std::size_t> first_row_chunk_;
  std::uint64_t prepared_for_build_ = ~std::uint64_t{0};  // list.builds when prepared
  std::size_t prepared_pairs_ = 0;
  int prepared_threads_ = 0;
  // Per chunk, the force evaluation whose pairs of the chunk's rows are computed (the
  // gathers that need them wait for it); one cache line each, written by one thread.
  struct alignas(64) PairsDone {
    std::atomic<std::uint64_t> pass{0};
    PairsDone() = default;
    PairsDone(const PairsDone& o) : pass(o.pass.load()) {}
    PairsDone& operator=(const PairsDone& o) {
      pass.store(o.pass.load());
      return *this;
    }
  };
  std::vector<PairsDone> pair_done_;
  // The bottom plate: the force evaluation whose forces and sums bottom_plate() has done,
  // the rows' chunks [0, bottom_rows_end_) that hold its pairs, and its sums: the drive's
  // power and the couplings' elastic energy, and per disk the coupling's viscous power
  // (added by finish_forces in disk order, as one thread would).
  PairsDone bottom_done_;
  std::size_t bottom_rows_end_ = 0;
  double bottom_drive_power_ = 0, bottom_elastic_ = 0;
  std::vector<double> bottom_viscous_;
  static void wait_for(const PairsDone& flag, std::uint64_t pass);  // until flag.pass is `pass`
  std::uint64_t force_evaluations_ = 0;
};

}  // namespace gouge::dem
