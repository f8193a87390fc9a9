#pragma once
/// @file vtk_output.hpp
/// @brief ParaView output of a run: VTK XML PolyData time series (paraview_view.hpp opens them).
///
/// Layout of an output folder `dir` (one series per particle set and per wall):
///
///   dir/particles.pvd                      ParaView Data collection: one <DataSet> per frame
///   dir/particles/particles_000000.vtp     frame 0 (VTK XML PolyData)
///   dir/particles/particles_000001.vtp     ...
///   dir/blade.pvd, dir/blade/blade_000000.vtp, ...
///   dir/open_in_paraview.pvsm, .py         open all series (paraview_view.hpp)
///
/// Every .vtp is written by vtkXMLPolyDataWriter in appended raw binary, zlib-compressed, with
/// double precision throughout, so that the files serve for post-processing (layer density,
/// velocity profiles) as well as for pictures. After each frame the .pvd is rewritten in full
/// (to a temporary file that is then renamed over the old one), so a run that stops mid-way, even
/// while writing, still leaves a series that ParaView reads up to the last complete frame.
///
/// Particles are vertices (one vtkVertex per owned particle; ghosts are images, not particles,
/// and are left out) carrying their state as point data. A wall is its surface triangulation
/// (wall_surface()) moved to the wall's pose at the time of the frame, with the velocity of the
/// wall material as point data and the force and torque the particles exert on it as field data.
/// Both kinds of data set also carry the frame time as the field array "TimeValue", which
/// ParaView uses when a single .vtp is opened without its .pvd.
///
/// The header does not include VTK: code that only calls write_particles()/write_wall() needs
/// neither VTK's headers nor its libraries beyond those pulvis_dem links.

#include "dem/clumps/bodies.hpp"
#include "dem/particles/particles.hpp"
#include "dem/walls/wall.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

class vtkPolyData;

namespace pulvis::dem {

/// One time series of PolyData frames: `<dir>/<name>/<name>_<index>.vtp` plus `<dir>/<name>.pvd`.
/// Frames are numbered 0, 1, 2, ... in the order they are written (six digits, more if needed).
/// A new series starts empty: an existing `<name>.pvd` is replaced at the first write, and
/// frames of an earlier run beyond the ones rewritten stay on disk but are no longer listed.
class VtkSeries {
public:
  /// One listed frame: its time and its file, relative to dir() (as written into the .pvd).
  struct Frame {
    double      time = 0;
    std::string file;
  };

  /// Creates `<dir>/<name>/` (and `dir`) if missing. `name` becomes part of file names: it must
  /// be non-empty and must not contain '/', '\\', control characters, or be "." or "..";
  /// otherwise throws InputError. A directory that cannot be created throws RunError.
  VtkSeries(std::filesystem::path dir, std::string name);

  /// Writes `data` as the next frame at simulation time `time` [s], then rewrites the .pvd.
  /// Throws RunError naming the file if either cannot be written.
  void write(double time, vtkPolyData* data);

  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] const std::string&           name() const { return name_; }
  /// `<dir>/<name>.pvd`.
  [[nodiscard]] std::filesystem::path pvd_path() const;
  /// Absolute-or-relative (as `dir` was given) path of frame k's .vtp.
  [[nodiscard]] std::filesystem::path     frame_path(std::size_t k) const;
  [[nodiscard]] const std::vector<Frame>& frames() const { return frames_; }
  /// Continues the series of a run restarted from a checkpoint: its frames are `frames` (those
  /// written before the checkpoint); the next write() is frame frames.size(), over any file a
  /// killed run left there. Rewrites the .pvd.
  void resume(std::vector<Frame> frames);

private:
  void write_pvd() const;

  std::filesystem::path dir_;
  std::string           name_;
  std::vector<Frame>    frames_;
};

/// Writes the owned particles [0, n_local) of `p` as the next frame of `series`. Point data:
///   radius, diameter [m]; velocity [m/s] (3); speed = |velocity| [m/s]; angular_velocity
///   [rad/s] (3); force [N] (3); id (uint32); material (uint16); temperature [K] when the store
///   has heat. With clumps (`bodies`), each sub-sphere is a point and also carries body (the body
///   id, int32, -1 for a free sphere) and body_speed = |V| of its body's centre [m/s]; its
///   temperature is its body's. Glyphs of radius `radius` show the shapes.
void write_particles(VtkSeries& series, double time, const ParticleStore& p,
                     const BodyStore* bodies = nullptr);

/// A named scalar per point.
struct PointArray {
  std::string         name;
  std::vector<double> values;
};

/// Writes points (vertices) with scalar point data as the next frame of `series`, such as the
/// layer analysis' per-grain values (app/analysis/layer_analysis.hpp).
void write_points(VtkSeries& series, double time, const std::vector<Vec3>& x,
                  const std::vector<PointArray>& arrays);

/// Writes the surface of `wall` at its current pose (Wall::set_time() must have been called for
/// `time`) as the next frame of `series`: triangles in world coordinates, point data "velocity"
/// (of the wall material, pose().velocity_at()), field data "force" and "torque" (Wall::force,
/// Wall::torque: what the particles exerted on the wall in the last force evaluation; the torque
/// is about "reference", also written) and "name".
void write_wall(VtkSeries& series, double time, const Wall& wall);

} // namespace pulvis::dem
