// Contact networks, contact types and counting.
#include "model/contact_network.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

namespace phigamma {

Network network_of(const std::vector<Term>& active) {
  Network n;
  n.terms.reserve(active.size());
  for (const Term& t : active) n.terms.push_back(t.state());
  std::sort(n.terms.begin(), n.terms.end());
  n.terms.erase(std::unique(n.terms.begin(), n.terms.end()), n.terms.end());
  return n;
}

Network primary_cell_network(const Network& net, const Packing& p) {
  // d = r_B - r_A + S(m) = w_B - w_A + S(m + o_B - o_A), w_k = r_k - S(o_k).
  Network out;
  out.terms = net.terms;
  for (TermState& s : out.terms) {
    const Eigen::Vector2i oA = p.box.cell_of(p.centre(s.key.A));
    const Eigen::Vector2i oB = p.box.cell_of(p.centre(s.key.B));
    s.key.shift.m1 += oB.x() - oA.x();
    s.key.shift.m2 += oB.y() - oA.y();
  }
  std::sort(out.terms.begin(), out.terms.end());
  return out;
}

Network canonical_network(const Network& net, const Packing& p) {
  // 1. Primary-cell gauge.
  std::vector<TermState> terms = primary_cell_network(net, p).terms;
  // 2. Spanning-forest gauge: re-wrap particles so that the shifts along a breadth-first tree of
  // the contacts (from the lowest index of each connected cluster, edges in sorted order) vanish.
  // Then the shifts no longer depend on where the centres sit relative to the cell edges (a
  // particle drifting across an edge along a family changes the primary-cell shifts, not these);
  // only ties between images of one pair with identical term types fall back to step 1.
  std::sort(terms.begin(), terms.end());
  const int N = p.N();
  std::vector<std::vector<int>> incident(N);
  for (int t = 0; t < static_cast<int>(terms.size()); ++t) {
    if (terms[t].key.A == terms[t].key.B) continue;
    incident[terms[t].key.A].push_back(t);
    incident[terms[t].key.B].push_back(t);
  }
  std::vector<Eigen::Vector2i> o(N, Eigen::Vector2i::Zero());
  std::vector<char> seen(N, 0);
  for (int root = 0; root < N; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    std::vector<int> queue{root};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q];
      for (int t : incident[u]) {
        const TermKey& k = terms[t].key;
        const int v = k.A == u ? k.B : k.A;
        if (seen[v]) continue;
        const Eigen::Vector2i m(k.shift.m1, k.shift.m2);
        o[v] = k.A == u ? Eigen::Vector2i(o[u] - m) : Eigen::Vector2i(o[u] + m);
        seen[v] = 1;
        queue.push_back(v);
      }
    }
  }
  Network out;
  out.terms = std::move(terms);
  for (TermState& s : out.terms) {
    s.key.shift.m1 += o[s.key.B].x() - o[s.key.A].x();
    s.key.shift.m2 += o[s.key.B].y() - o[s.key.A].y();
  }
  std::sort(out.terms.begin(), out.terms.end());
  return out;
}

std::string signature(const Network& net) {
  std::ostringstream os;
  bool first = true;
  for (const TermState& s : net.terms) {
    if (!first) os << ';';
    first = false;
    if (s.key.a == 0) {
      os << s.key.A << '-' << s.key.B;
    } else {
      os << s.key.A << '>' << s.key.B << ':' << (s.key.a > 0 ? '+' : '-') << ':';
      if (s.interior) {
        os << 'm';
      } else {
        os << 'e' << (s.end > 0 ? '+' : '-');
      }
    }
    os << '@' << s.key.shift.m1 << ',' << s.key.shift.m2;
  }
  return os.str();
}

namespace {

/// The pair image a term belongs to, oriented i <= j (self images: canonical sign of the shift).
struct PairKey {
  int i, j, m1, m2;
  auto operator<=>(const PairKey&) const = default;
};

PairKey pair_of(const TermKey& k) {
  PairKey p{k.A, k.B, k.shift.m1, k.shift.m2};
  const bool flip = k.A > k.B || (k.A == k.B && !(k.shift.m2 > 0 || (k.shift.m2 == 0 && k.shift.m1 > 0)));
  if (flip) p = {k.B, k.A, -k.shift.m1, -k.shift.m2};
  return p;
}

}  // namespace

std::vector<Contact> contacts_of(const Network& net, Shape shape) {
  std::vector<Contact> out;
  if (shape == Shape::disk) {
    for (const TermState& s : net.terms) out.push_back({s.key.A, s.key.B, false, {s}});
    return out;
  }
  std::set<TermState> present(net.terms.begin(), net.terms.end());
  std::set<TermState> used;
  for (const TermState& s : net.terms) {
    if (used.count(s)) continue;
    Contact c{s.key.A, s.key.B, !s.interior, {s}};
    if (!s.interior) {
      // Coincident partner: focus `end` of A against the segment of B, clamped at end a of B.
      const TermState partner{{s.key.B, s.key.A, s.end, {-s.key.shift.m1, -s.key.shift.m2}},
                              false, s.key.a};
      if (!(partner == s) && present.count(partner) && !used.count(partner)) {
        c.terms.push_back(partner);
        used.insert(partner);
      }
    }
    used.insert(s);
    out.push_back(std::move(c));
  }
  return out;
}

ContactCounts count_contacts(const Network& net, Shape shape) {
  ContactCounts c;
  const std::vector<Contact> contacts = contacts_of(net, shape);
  c.constraints = static_cast<int>(contacts.size());
  if (shape == Shape::disk) {
    c.total = c.constraints;
    return c;
  }
  // Interior terms per pair image and direction, to find middle-middle pairs.
  std::map<PairKey, std::pair<int, int>> interior;  // (A == i, A == j) counts
  for (const Contact& k : contacts) {
    if (k.end_end) {
      ++c.end_end;
      continue;
    }
    const TermKey& key = k.terms.front().key;
    const PairKey pk = pair_of(key);
    auto& cnt = interior[pk];
    const bool from_i = key.A == pk.i && (key.A != key.B || (key.shift.m1 == pk.m1 && key.shift.m2 == pk.m2));
    (from_i ? cnt.first : cnt.second) += 1;
  }
  for (const auto& [pk, cnt] : interior) {
    const int mm = std::min(cnt.first, cnt.second);
    c.middle_middle += mm;
    c.end_middle += cnt.first + cnt.second - 2 * mm;
  }
  c.total = c.end_end + c.end_middle + c.middle_middle;
  return c;
}

NetworkDiff diff(const Network& before, const Network& after) {
  NetworkDiff d;
  std::map<TermKey, TermState> b, a;
  for (const auto& s : before.terms) b[s.key] = s;
  for (const auto& s : after.terms) a[s.key] = s;
  for (const auto& [k, s] : b) {
    auto it = a.find(k);
    if (it == a.end()) {
      d.removed.push_back(s);
    } else if (!(it->second == s)) {
      d.retyped.push_back(it->second);
    }
  }
  for (const auto& [k, s] : a) {
    if (!b.count(k)) d.added.push_back(s);
  }
  return d;
}

}  // namespace phigamma
