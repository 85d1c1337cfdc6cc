#include <polyfab/fabrication/soup.h>

#include <Eigen/Dense>
#include <algorithm>

namespace polyfab::fabrication {

PieceSoup clusterSoup(const mapping::Pieces& pieces, const std::vector<int>& members,
                      const std::vector<int>& clusterOfPiece) {
  PieceSoup soup;
  const auto groupOf = [&](int piece) {
    return piece < 0 ? -1 : clusterOfPiece.empty() ? piece : clusterOfPiece[piece];
  };
  const int self = members.empty() ? -1 : groupOf(members.front());
  std::vector<std::uint8_t> member(pieces.pieces.size(), 0);
  for (int m : members) member[m] = 1;
  // A face is kept unless it is an interface to a piece of the same cluster.
  const auto keptAcross = [&](int across) {
    return !(across >= 0 &&
             (member[across] || (!clusterOfPiece.empty() && groupOf(across) == self)));
  };
  const auto kept = [&](const mapping::PieceMesh& piece, std::size_t q) {
    return keptAcross(piece.neighbours[q]);
  };
  const auto keptTriangle = [&](const mapping::PieceMesh& piece, std::size_t t) {
    return keptAcross(piece.triangleNeighbours[t]);
  };
  // Local vertex ids in order of first use, in a per-thread table over the global vertices
  // (reset after use, so a call costs its own size).
  thread_local std::vector<int> local;
  local.resize(pieces.points.size(), -1);
  std::vector<int> globals;  // of the soup's points, to reset the table
  struct Reset {
    std::vector<int>& table;
    const std::vector<int>& used;
    ~Reset() {
      for (int g : used) table[std::size_t(g)] = -1;
    }
  } reset{local, globals};  // also on an exception
  const auto use = [&](int g) {
    int& l = local[std::size_t(g)];
    if (l >= 0) return;
    l = int(soup.points.size());
    globals.push_back(g);
    soup.points.push_back(pieces.points[g]);
    // Lattice coordinates: integers for lattice pieces, real for exact ones.
    soup.latticePoints.push_back(pieces.exactLatticePoints.empty()
                                     ? pieces.latticePoints[g].cast<double>().eval()
                                     : pieces.exactLatticePoints[g]);
  };
  for (int m : members) {
    const mapping::PieceMesh& piece = pieces.pieces[m];
    for (std::size_t q = 0; q < piece.quads.size(); ++q)
      if (kept(piece, q))
        for (int g : piece.quads[q]) use(g);
    for (std::size_t t = 0; t < piece.triangles.size(); ++t)
      if (keptTriangle(piece, t))
        for (int g : piece.triangles[t]) use(g);
  }
  const auto vertex = [&](int g) { return local[std::size_t(g)]; };
  for (int m : members) {
    const mapping::PieceMesh& piece = pieces.pieces[m];
    for (std::size_t q = 0; q < piece.quads.size(); ++q) {
      if (!kept(piece, q)) continue;
      const auto& f = piece.quads[q];
      const int v[4] = {vertex(f[0]), vertex(f[1]), vertex(f[2]), vertex(f[3])};
      for (const auto& t : {std::array<int, 3>{v[0], v[1], v[2]}, {v[0], v[2], v[3]}}) {
        soup.triangles.push_back(pieces.mirrored ? std::array<int, 3>{t[0], t[2], t[1]} : t);
        soup.neighbours.push_back(groupOf(piece.neighbours[q]));
      }
    }
    for (std::size_t k = 0; k < piece.triangles.size(); ++k) {
      if (!keptTriangle(piece, k)) continue;
      const auto& f = piece.triangles[k];
      const std::array<int, 3> t{vertex(f[0]), vertex(f[1]), vertex(f[2])};
      soup.triangles.push_back(pieces.mirrored ? std::array<int, 3>{t[0], t[2], t[1]} : t);
      soup.neighbours.push_back(groupOf(piece.triangleNeighbours[k]));
    }
  }
  return soup;
}

void FrameMoments::add(const Eigen::Vector3d& latticePoint, const Eigen::Vector3d& modelPoint) {
  const Eigen::Vector3d& l = latticePoint;
  count += 1;
  lattice += l;
  model += modelPoint;
  latticeLattice += l * l.transpose();
  modelLattice += modelPoint * l.transpose();
}

FrameMoments& FrameMoments::operator+=(const FrameMoments& o) {
  count += o.count;
  lattice += o.lattice;
  model += o.model;
  latticeLattice += o.latticeLattice;
  modelLattice += o.modelLattice;
  return *this;
}

Eigen::Matrix3d FrameMoments::frame() const {
  if (count < 4) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d lc = lattice / count, pc = model / count;
  // Centred second moments: sum (l - lc)(l - lc)^T and sum (p - pc)(l - lc)^T.
  const Eigen::Matrix3d ll = latticeLattice - count * lc * lc.transpose();
  const Eigen::Matrix3d pl = modelLattice - count * pc * lc.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(ll);
  if (!lu.isInvertible()) return Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d a = pl * lu.inverse();  // p - pc ~ a (l - lc)
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) = -u.col(2);  // mirrored map
  return u * svd.matrixV().transpose();
}

Eigen::Matrix3d latticeFrame(const PieceSoup& soup) {
  FrameMoments m;
  for (std::size_t i = 0; i < soup.points.size(); ++i) m.add(soup.latticePoints[i], soup.points[i]);
  return m.frame();
}

double soupVolume(const PieceSoup& soup) {
  double v = 0;
  for (const auto& t : soup.triangles)
    v += soup.points[t[0]].dot(soup.points[t[1]].cross(soup.points[t[2]]));
  return v / 6;
}

double triangleArea(const PieceSoup& soup, std::size_t triangle) {
  const auto& t = soup.triangles[triangle];
  return 0.5 * (soup.points[t[1]] - soup.points[t[0]])
                   .cross(soup.points[t[2]] - soup.points[t[0]])
                   .norm();
}

}  // namespace polyfab::fabrication
