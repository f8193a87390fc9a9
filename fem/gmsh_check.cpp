/// @file gmsh_check.cpp
/// @brief Line-by-line check of a Gmsh ASCII mesh (gmsh_check.hpp).
#include "fem/gmsh_check.hpp"

#include "base/error.hpp"
#include "base/number_text.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace pulvis::fem {

namespace {

/// Nodes per element type (Gmsh numbering) for the types deal.II reads, and their dimension.
struct ElementType {
  int nodes;
  int dim;
};
const std::map<int, ElementType> kTypes = {
    {15, {1, 0}}, // point
    {1, {2, 1}},  // line
    {2, {3, 2}},  // triangle
    {3, {4, 2}},  // quadrangle
    {4, {4, 3}},  // tetrahedron
    {5, {8, 3}},  // hexahedron
    {6, {6, 3}},  // prism
    {7, {5, 3}},  // pyramid
};

class MshReader {
public:
  MshReader(const std::filesystem::path& file, const std::set<int>& tags)
      : file_(file), tags_(tags), in_(file) {
    if (!in_)
      throw InputError(fmt::format("{}: cannot open the Gmsh file", file.string()));
  }

  void check() {
    std::string line;
    bool        format = false;
    while (next(line)) {
      if (line.empty())
        continue;
      if (line.front() != '$')
        fail(fmt::format("expected a section such as $Nodes, found '{}'", shorten(line)));
      const std::string name = line.substr(1);
      if (name == "MeshFormat") {
        read_format();
        format = true;
      } else if (!format) {
        fail("the file must begin with $MeshFormat");
      } else if (name == "Nodes") {
        version_ >= 4 ? read_nodes_4() : read_nodes_2();
      } else if (name == "Elements") {
        if (coordinates_.empty())
          fail("$Elements before $Nodes");
        version_ >= 4 ? read_elements_4() : read_elements_2();
      } else {
        skip_section(name);
      }
    }
    if (!format)
      fail("no $MeshFormat: not a Gmsh mesh");
    if (coordinates_.empty())
      fail("no $Nodes section");
    if (volumes_ == 0)
      fail("no volume cells (hexahedra, tetrahedra, prisms or pyramids) in $Elements");
  }

private:
  bool next(std::string& line) {
    if (!std::getline(in_, line))
      return false;
    ++line_;
    line.erase(line.find_last_not_of(" \t\r") + 1);
    line.erase(0, line.find_first_not_of(" \t"));
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", file_.string(), line_, what));
  }
  static std::string shorten(const std::string& s) {
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
  }
  /// The fields of the next line, each a finite number; `what` names the line in messages.
  std::vector<double> numbers(const char* what) {
    std::string line;
    if (!next(line))
      fail(fmt::format("the file ends where {} belongs", what));
    if (!line.empty() && line.front() == '$')
      fail(fmt::format("'{}' where {} belongs: the section holds fewer entries than it announces",
                       line, what));
    std::istringstream  ss(line);
    std::vector<double> out;
    for (std::string f; ss >> f;) {
      const auto v = parse_number(f);
      if (!v)
        fail(fmt::format("'{}' in {} is not a finite number", f, what));
      out.push_back(*v);
    }
    return out;
  }
  static bool integral(double v) { return v == double(long(v)); }
  long        count(double v, const char* what) const {
           if (!integral(v) || v < 0)
      fail(fmt::format("{} {:g} is not a count", what, v));
    return long(v);
  }
  void end_of(const std::string& name) {
    std::string line;
    while (next(line) && line.empty()) {
    }
    if (line != "$End" + name)
      fail(fmt::format("expected $End{} (the section holds more entries than it announces, or is "
                       "not closed), found '{}'",
                       name, shorten(line)));
  }

  void read_format() {
    const auto v = numbers("the format line 'version file-type data-size'");
    if (v.size() != 3)
      fail("the format line is 'version file-type data-size', e.g. '2.2 0 8' or '4.1 0 8'");
    version_ = v[0];
    if (!((version_ >= 2 && version_ < 3) || version_ == 4.1))
      fail(fmt::format("Gmsh format {:g} is not one deal.II reads: save as MSH 2.2 or 4.1",
                       version_));
    if (v[1] != 0)
      fail("a binary Gmsh file: save it as ASCII (Gmsh: File > Export, 'Save all', ASCII)");
    end_of("MeshFormat");
  }

  void read_nodes_2() {
    const auto head = numbers("the node count");
    if (head.size() != 1)
      fail("$Nodes of MSH 2 begins with the node count alone");
    const long n = count(head[0], "node count");
    for (long k = 0; k < n; ++k) {
      const auto v = numbers("a node 'id x y z'");
      if (v.size() != 4 || !integral(v[0]))
        fail("a node is 'id x y z'");
      add_node(long(v[0]), {v[1], v[2], v[3]});
    }
    end_of("Nodes");
  }

  void read_nodes_4() {
    const auto head = numbers("'numEntityBlocks numNodes minNodeTag maxNodeTag'");
    if (head.size() != 4)
      fail("$Nodes of MSH 4.1 begins with 'numEntityBlocks numNodes minNodeTag maxNodeTag'");
    const long blocks = count(head[0], "block count"), total = count(head[1], "node count");
    long       seen = 0;
    for (long b = 0; b < blocks; ++b) {
      const auto e = numbers("a node block 'entityDim entityTag parametric numNodesInBlock'");
      if (e.size() != 4)
        fail("a node block begins with 'entityDim entityTag parametric numNodesInBlock'");
      const long        n = count(e[3], "node count of the block");
      std::vector<long> ids;
      for (long k = 0; k < n; ++k) {
        const auto t = numbers("a node tag");
        if (t.size() != 1 || !integral(t[0]))
          fail("a node tag line holds one integer");
        ids.push_back(long(t[0]));
      }
      for (long k = 0; k < n; ++k) {
        const auto v = numbers("a node's coordinates 'x y z'");
        if (v.size() < 3)
          fail("a node's coordinates are 'x y z'");
        add_node(ids[std::size_t(k)], {v[0], v[1], v[2]});
      }
      seen += n;
    }
    if (seen != total)
      fail(fmt::format("$Nodes announces {} nodes, its blocks hold {}", total, seen));
    end_of("Nodes");
  }

  void add_node(long id, const std::array<double, 3>& x) {
    if (!coordinates_.emplace(id, x).second)
      fail(fmt::format("node {} is defined twice", id));
  }

  void read_elements_2() {
    const auto head = numbers("the element count");
    if (head.size() != 1)
      fail("$Elements of MSH 2 begins with the element count alone");
    const long n = count(head[0], "element count");
    for (long k = 0; k < n; ++k) {
      const auto v = numbers("an element 'id type ntags tags... nodes...'");
      if (v.size() < 3 || !integral(v[1]) || !integral(v[2]))
        fail("an element is 'id type ntags tags... nodes...'");
      const auto type  = element_type(v[1]);
      const long ntags = count(v[2], "tag count");
      if (long(v.size()) != 3 + ntags + type.nodes)
        fail(fmt::format("an element of type {:g} has {} nodes after its {} tags; this line has "
                         "{} numbers in all",
                         v[1], type.nodes, ntags, v.size()));
      if (type.dim == 3 && ntags > 0 && !tags_.empty() && !tags_.count(int(v[3])))
        fail(fmt::format("a volume cell with physical tag {:g}, which the scene's "
                         "substrate.mesh.gmsh.materials does not name",
                         v[3]));
      check_element(type, std::vector<double>(v.begin() + 3 + ntags, v.end()));
    }
    end_of("Elements");
  }

  void read_elements_4() {
    const auto head = numbers("'numEntityBlocks numElements minElementTag maxElementTag'");
    if (head.size() != 4)
      fail("$Elements of MSH 4.1 begins with 'numEntityBlocks numElements minTag maxTag'");
    const long blocks = count(head[0], "block count"), total = count(head[1], "element count");
    long       seen = 0;
    for (long b = 0; b < blocks; ++b) {
      const auto e = numbers("an element block 'entityDim entityTag elementType numElements'");
      if (e.size() != 4)
        fail("an element block begins with 'entityDim entityTag elementType numElementsInBlock'");
      const auto type = element_type(e[2]);
      const long n    = count(e[3], "element count of the block");
      for (long k = 0; k < n; ++k) {
        const auto v = numbers("an element 'tag nodes...'");
        if (long(v.size()) != 1 + type.nodes)
          fail(fmt::format("an element of type {:g} is its tag and {} nodes; this line has {} "
                           "numbers",
                           e[2], type.nodes, v.size()));
        check_element(type, std::vector<double>(v.begin() + 1, v.end()));
      }
      seen += n;
    }
    if (seen != total)
      fail(fmt::format("$Elements announces {} elements, its blocks hold {}", total, seen));
    end_of("Elements");
  }

  ElementType element_type(double t) const {
    const auto it = integral(t) ? kTypes.find(int(t)) : kTypes.end();
    if (it == kTypes.end())
      fail(fmt::format("element type {:g} is not one deal.II reads (points 15, lines 1, triangles "
                       "2, quadrangles 3, tetrahedra 4, hexahedra 5, prisms 6, pyramids 7)",
                       t));
    return it->second;
  }

  void check_element(const ElementType& type, const std::vector<double>& nodes) {
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const double id : nodes) {
      const auto it = integral(id) ? coordinates_.find(long(id)) : coordinates_.end();
      if (it == coordinates_.end())
        fail(fmt::format("the element names node {:g}, which $Nodes does not define", id));
      for (int d = 0; d < 3; ++d) {
        lo[std::size_t(d)] = std::min(lo[std::size_t(d)], it->second[std::size_t(d)]);
        hi[std::size_t(d)] = std::max(hi[std::size_t(d)], it->second[std::size_t(d)]);
      }
    }
    if (type.dim == 3) {
      ++volumes_;
      // A volume cell whose nodes span no volume (all on one plane, line or point) has no
      // Jacobian: the solver would divide by zero.
      int flat = 0;
      for (int d = 0; d < 3; ++d)
        flat += !(hi[std::size_t(d)] > lo[std::size_t(d)]);
      if (flat > 0)
        fail("a degenerate volume cell: its nodes span no volume (they lie on one plane, line or "
             "point)");
    }
  }

  void skip_section(const std::string& name) {
    std::string line;
    while (next(line))
      if (line == "$End" + name)
        return;
    fail(fmt::format("${} is never closed by $End{}", name, name));
  }

  std::filesystem::path                 file_;
  const std::set<int>&                  tags_;
  std::ifstream                         in_;
  int                                   line_    = 0;
  double                                version_ = 0;
  std::map<long, std::array<double, 3>> coordinates_;
  long                                  volumes_ = 0;
};

} // namespace

void check_gmsh_file(const std::filesystem::path& file, const std::set<int>& physical_tags) {
  MshReader(file, physical_tags).check();
}

} // namespace pulvis::fem
