// The jobs of a diagram run, resumable: the branch through the start traced up and down, branch
// switching at every pitchfork of a symmetric branch, then the pitchfork curves. One job logic
// under every front end: continue_diagram keeps the diagram in memory, `swimcont continue` in an
// output folder written after every job, from which --resume goes on (COCO's restart from a
// run's labels). The store says what exists; run_diagram does what is missing, in the order of
// a fresh run.
//
//   MyFolderStore store(...);                          // implements DiagramStore
//   std::vector<FollowedCurve> curves = run_diagram(model, p, settings, store, [&] { return start; });
#pragma once

#include <swimcont/swimcont.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

// Where a branch comes from (manifest.json's "origin").
enum class BranchOrigin {
  up,            // from the start, the parameter increasing
  down,          // from the start, decreasing
  switch_plus,   // born at a pitchfork, the first of its two branches
  switch_minus,  // the second
};
const char* to_string(BranchOrigin origin);  // "up", "down", "switch+", "switch-"
std::optional<BranchOrigin> parse_branch_origin(std::string_view text);

// A branch as a store holds it: what planning the next jobs and switching need (parameters,
// labels, pitchforks); orbits only at labelled points, on request (DiagramStore::labelled_orbit).
struct StoredPoint {
  double parameter = 0.0;  // the free parameter
  int label = 0;           // > 0 for labelled points
  std::string label_type;  // "start", "end", "pitchfork", ...
};
struct StoredPitchfork {
  int label = 0;
  std::optional<bool> stable_before, stable_after;
  std::string criticality;  // "supercritical", "subcritical" or empty
};
struct StoredBranch {
  int id = 0;
  BranchOrigin origin = BranchOrigin::up;
  int parent = -1, parent_label = -1;
  OrbitSymmetry symmetry = OrbitSymmetry::none;
  StopReason stop = StopReason::none;
  std::string stop_message;
  std::vector<StoredPoint> points;
  std::vector<StoredPitchfork> pitchforks;  // the pitchforks located on this branch
};

// The record a diagram run reads and adds to (SUNDIALS-style: the run needs these operations
// and nothing else of its keeper). Branch ids are 1, 2, ... in the order added.
class DiagramStore {
 public:
  virtual ~DiagramStore() = default;
  virtual std::vector<StoredBranch> branches() const = 0;
  virtual std::vector<int> switched() const = 0;  // pitchforks whose branch switching is done
  virtual int next_label() const = 0;             // the first label not used yet
  virtual Orbit labelled_orbit(int label) const = 0;
  // Adds branch b of a job, its labels (points and special points) shifted by label_offset
  // first. target 0: a new branch, id = count + 1; else b continues branch `target`, whose last
  // point is b's first (dropped). Returns the branch's id.
  virtual int add(Branch& b, int target, BranchOrigin origin, int label_offset) = 0;
  virtual void set_stop(int id, StopReason stop, const std::string& message) = 0;
  virtual void set_criticality(int pitchfork_label, const std::string& criticality) = 0;
  virtual void mark_switched(int pitchfork_label) = 0;
  // After every job: a store that persists writes here, so an interrupted run loses nothing.
  virtual void job_finished() {}
};

// Puts branch b of a job into a store's numbering (for DiagramStore::add): the labels of its
// points from `first` on and of its special points shifted by label_offset, its special points
// put on branch `id` with their indices shifted by index_offset (the store's points before b's
// `first`). Returns the store's next label: one past the largest, at least next_label.
int renumber_job_branch(Branch& b, size_t first, int label_offset, int id, int index_offset, int next_label);

// A store that keeps the branches in memory, every point with its orbit: continue_diagram's.
// run_diagram again on the same store after an interrupt goes on where it stopped (as
// `swimcont continue --resume` from a folder).
class MemoryDiagramStore final : public DiagramStore {
 public:
  MemoryDiagramStore(const Model& model, std::string parameter) : model_(model), parameter_(std::move(parameter)) {}

  std::vector<StoredBranch> branches() const override;
  std::vector<int> switched() const override { return switched_; }
  int next_label() const override { return next_label_; }
  Orbit labelled_orbit(int label) const override;
  int add(Branch& b, int target, BranchOrigin origin, int label_offset) override;
  void set_stop(int id, StopReason stop, const std::string& message) override;
  void set_criticality(int pitchfork_label, const std::string& criticality) override;
  void mark_switched(int pitchfork_label) override { switched_.push_back(pitchfork_label); }

  // The branches so far (no curves: run_diagram returns them).
  Diagram diagram() const { return {parameter_, branches_, {}}; }

 private:
  const Model& model_;
  std::string parameter_;
  std::vector<Branch> branches_;
  std::vector<BranchOrigin> origins_;
  std::vector<int> switched_;
  int next_label_ = 1;
};

struct DiagramRunObserver {
  // After every accepted step, with the store's branch ids and labels (branch 0: a branch
  // recomputed on resume and dropped, as the other half of a switch whose partner was kept).
  StepCallback on_step;
  PitchforkCurvesObserver curves;
};

// Everything `settings` asks for that `store` lacks, in the order of a fresh run: interrupted
// branches continued from their last point, then the traces from the start (`start` is called
// only when no stored branch holds the start orbit), then branch switching at every pitchfork
// of a symmetric branch not yet switched; then, unless interrupted, the pitchfork curves
// (settings.follow), returned. `parameters`: every parameter of the run (the free one is the
// start's). SettingsError for invalid settings; numerical failures end their branch.
std::vector<FollowedCurve> run_diagram(const Model& model, const Eigen::VectorXd& parameters,
                                       const DiagramSettings& settings, DiagramStore& store,
                                       const std::function<Orbit()>& start, const DiagramRunObserver& observer = {});

}  // namespace swimcont
