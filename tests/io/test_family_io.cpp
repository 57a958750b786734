// Tests of src/io/family_io: what read_families_and_events gives back of what
// write_families_and_events wrote (the round trip that resumes interrupted maps).
#include "io/family_io.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/h5_util.hpp"
#include "io/scratch.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

TermState term(int A, int B, int a, int m1, int m2, bool interior, int end) {
  TermState s;
  s.key = {A, B, a, {m1, m2}};
  s.interior = interior;
  s.end = end;
  return s;
}

/// Two events with every field away from its default; the first with both packings.
std::vector<EventRecord> events() {
  EventRecord e;
  e.kind = EventKind::contact_close;
  e.point = true;
  e.tau = 0.125;
  e.gamma = 0.125, e.phi = 0.83, e.P = 1.5e-4;
  e.gamma_after = 0.125, e.phi_after = 0.83, e.P_after = 1.5e-4;
  e.dU = 0, e.dSigma = 0, e.dG = -3e-3, e.dphi = 0;
  e.added = {term(0, 3, 1, 0, -1, true, 0), term(2, 5, -1, 1, 0, false, -1)};
  e.retyped = {term(1, 4, 1, 0, 0, false, 1)};
  e.before = test::random_state(6, 2.0, 0.83, 0.125, 7);
  e.after = test::random_state(6, 2.0, 0.83, 0.125, 8);
  e.family_before = 0, e.family_after = 1;
  EventRecord j = e;
  j.kind = EventKind::instability;
  j.point = false;
  j.dU = -2.5e-9;
  j.added.clear();
  j.retyped.clear();
  j.removed = {term(5, 0, -1, -1, 1, true, 0), term(3, 4, 1, 0, 0, true, 0), term(0, 1, 1, 0, 0, false, 1)};
  j.before = j.after = Packing{};
  j.family_before = 1, j.family_after = -1;
  j.slider_loaded = true;
  return {e, j};
}

std::vector<FamilyRecord> families() {
  FamilyRecord f;
  f.id = 0;
  f.signature = "n6:a";
  f.klass = "upward";
  f.curvature = 0.5;
  f.reset_ranges();
  f.extend_ranges(0.0, 0.82, 1e-7);
  f.end_event = 0;
  FamilyRecord g = f;
  g.id = 1;
  g.signature = "n6:b";
  g.start_event = 0;
  g.end_event = 1;
  return {f, g};
}

/// What read_families_and_events gives back of the file at `path`.
void read_back(const std::string& path, std::vector<FamilyRecord>& fam, std::vector<EventRecord>& ev) {
  const H5::H5File f = h5::open_file(path);
  read_families_and_events(f, fam, ev);
}

TEST(io_FamilyIo, EventTermsAndStatesSurviveTheRoundTrip) {
  test::ScratchDir dir;
  const std::vector<EventRecord> ev = events();
  const std::vector<char> with_state = {1, 0};
  {
    H5::H5File f = h5::create_file(dir.file("a.h5"));
    write_families_and_events(f, families(), ev, &with_state);
    h5::close_file(f);
  }
  std::vector<FamilyRecord> fam;
  std::vector<EventRecord> back;
  read_back(dir.file("a.h5"), fam, back);
  ASSERT_EQ(fam.size(), 2u);
  EXPECT_EQ(fam[1].signature, "n6:b");
  ASSERT_EQ(back.size(), ev.size());
  for (std::size_t k = 0; k < ev.size(); ++k) {
    EXPECT_EQ(back[k].kind, ev[k].kind) << k;
    EXPECT_EQ(back[k].point, ev[k].point) << k;
    EXPECT_EQ(back[k].dU, ev[k].dU) << k;
    EXPECT_EQ(back[k].added, ev[k].added) << k;
    EXPECT_EQ(back[k].removed, ev[k].removed) << k;
    EXPECT_EQ(back[k].retyped, ev[k].retyped) << k;
    EXPECT_EQ(back[k].family_before, ev[k].family_before) << k;
    EXPECT_EQ(back[k].family_after, ev[k].family_after) << k;
    EXPECT_EQ(back[k].slider_loaded, ev[k].slider_loaded) << k;
  }
  EXPECT_EQ(back[0].before.q, ev[0].before.q);
  EXPECT_EQ(back[0].after.q, ev[0].after.q);
  EXPECT_EQ(back[1].before.N(), 0);

  // Written again, the read records give the same event table (a resumed map is the same file).
  {
    H5::H5File f = h5::create_file(dir.file("b.h5"));
    write_families_and_events(f, fam, back, &with_state);
    h5::close_file(f);
  }
  const H5::H5File a = h5::open_file(dir.file("a.h5")), b = h5::open_file(dir.file("b.h5"));
  for (const char* name :
       {"events/n_added", "events/n_removed", "events/n_retyped", "events/has_state", "events/slider_loaded"}) {
    EXPECT_EQ(h5::read_int64_dataset(a, name), h5::read_int64_dataset(b, name)) << name;
  }
  EXPECT_EQ(h5::read_int64_dataset(a, "events/n_added"), (std::vector<std::int64_t>{2, 0}));
  EXPECT_EQ(h5::read_int64_dataset(a, "events/n_removed"), (std::vector<std::int64_t>{0, 3}));
  EXPECT_EQ(h5::read_int64_dataset(a, "events/slider_loaded"), (std::vector<std::int64_t>{0, 1}));
}

// Files (checkpoints of an interrupted run) written before `slider_loaded` existed are read
// as having no such ends.
TEST(io_FamilyIo, EventsWithoutTheSliderLoadedDatasetReadAsNone) {
  test::ScratchDir dir;
  const std::vector<char> with_state = {1, 0};
  {
    H5::H5File f = h5::create_file(dir.file("a.h5"));
    write_families_and_events(f, families(), events(), &with_state);
    h5::open_group(f, "events").unlink("slider_loaded");
    h5::close_file(f);
  }
  std::vector<FamilyRecord> fam;
  std::vector<EventRecord> back;
  read_back(dir.file("a.h5"), fam, back);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FALSE(back[0].slider_loaded);
  EXPECT_FALSE(back[1].slider_loaded);
}

}  // namespace
}  // namespace phigamma
