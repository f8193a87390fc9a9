#pragma once
/// @file paraview_view.hpp
/// @brief What ParaView shows of a run, and the two files that open it: a state file for the
/// GUI alone and a Python script for ParaView's Python.
///
///   dir/open_in_paraview.pvsm   `paraview --state=dir/open_in_paraview.pvsm`: ParaView's own XML
///                               state, loaded by the GUI without Python (Debian 12's `paraview`
///                               package installs beside libvtk9-dev; its Python does not)
///   dir/open_in_paraview.py     `pvpython dir/open_in_paraview.py [--screenshot F.png]`, or
///                               `paraview --script=...`, where ParaView's Python is available
///
/// Both open the same view: the series of the run (particles as spheres of their radius, walls as
/// semi-transparent grey surfaces, the substrate's temperature field) at the last written frame,
/// with one camera and colour ranges that hold over the whole series, so that no frame saturates.
/// The run rewrites both after every frame (a run stopped early still opens on its last frame).
///
/// Colour ranges (ColourRange): temperature from the lowest to the highest temperature of any
/// particle or substrate point in any frame (one colour map for both, so equal colours are equal
/// temperatures); speed from 0 to the largest 99th-percentile particle speed of any frame, so
/// that one particle flung off does not wash out the rest. Particles are coloured by temperature
/// when the scene has heat, else by speed; the other map is set up too, for the GUI's colour menu.

#include "base/vec3.hpp"
#include "dem/clumps/bodies.hpp"
#include "dem/particles/particles.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pulvis::dem {

/// The range of a quantity over the frames written so far.
struct ColourRange {
  double lo   = 0;
  double hi   = 0;
  bool   seen = false; ///< false until the first value

  void include(double lo_value, double hi_value);
  /// The range a colour map can use: [lo, hi] widened to a nonzero width where all values were
  /// equal (by 1e-6 of the value, at least 1e-12).
  [[nodiscard]] double shown_lo() const;
  [[nodiscard]] double shown_hi() const;
};

/// Where the camera is and looks (the same in the state file and the script).
struct ParaviewCamera {
  Vec3 position;
  Vec3 focal_point;
  Vec3 view_up{0, 0, 1};
};

/// Looks at the box [lower, upper] from the front right, above (z up), from a distance at which
/// its bounding sphere fills the 30 degree view angle with a 10 % margin.
[[nodiscard]] ParaviewCamera frame_camera(const Vec3& lower, const Vec3& upper);

/// One series in the view: `<dir>/<file>.pvd` (file is `name`, or `folder/name` for fields).
struct ParaviewSeries {
  std::string file;
  bool        shown = true; ///< listed in the pipeline; drawn only if shown
};

/// A run's view, kept up to date by the run as it writes frames.
struct ParaviewView {
  std::string                 particles = "particles"; ///< series; empty: no particles
  bool                        particles_have_temperature = false;
  std::vector<ParaviewSeries> walls;  ///< polygonal surfaces, drawn grey and semi-transparent
  std::vector<ParaviewSeries> fields; ///< unstructured grids with point data "temperature"
  ColourRange                 speed;
  ColourRange                 temperature;
  double                      start_time = 0; ///< the first frame's time
  double                      time       = 0; ///< the frame shown: the last one written
  bool                        has_frames = false;
  Vec3                        frame_lower; ///< the box the camera frames
  Vec3                        frame_upper;
  bool                        framed = false;

  /// Takes in the particles of a frame at `t`: the speed and temperature ranges, the frame time,
  /// and their bounding box (the camera's target, joined with include_box()).
  void include_particles(double t, const ParticleStore& p);
  /// Adds [lower, upper] to the framed box (the substrate's bounding box).
  void include_box(const Vec3& lower, const Vec3& upper);
};

/// Writes `<dir>/open_in_paraview.pvsm`. Data file names in it are absolute (made so from `dir`),
/// so that `paraview --state=...` works from any folder; a moved output folder opens with the GUI's
/// "Load State" and "Search files under specified directory", or with the script.
/// Throws RunError naming the file if it cannot be written.
void write_paraview_state(const std::filesystem::path& dir, const ParaviewView& view);

/// Writes `<dir>/open_in_paraview.py` (paraview.simple; finds the series next to itself).
/// Throws RunError naming the file if it cannot be written.
void write_paraview_script(const std::filesystem::path& dir, const ParaviewView& view);

/// Both of the above; series names are checked first (InputError for a name that is not a plain
/// file name, see VtkSeries).
void write_paraview_files(const std::filesystem::path& dir, const ParaviewView& view);

} // namespace pulvis::dem
