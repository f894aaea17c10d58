// Every GL backend under every context gives the CPU reference's indices and offsets bit for bit.
// The same test bodies run for each (backend, context) pair; see gl_test_contexts.h for what
// happens where a context is missing.
#include <gtest/gtest.h>

#include <sstream>

#include "gl_test_contexts.h"
#include "kcbp/error.h"
#include "kcbp/gl_search.h"
#include "support_problems.h"

namespace kcbp::test {
namespace {

// Compares with the reference and returns the stats of the GL search (for checks on how the
// answer was reached).
GlSearchStats expect_same_as_reference(const SupportSearch& gl, const OwnedProblem& p) {
  const SupportProblem problem = p.view();
  SupportResult want, got;
  make_cpu_reference_search()->search(problem, want);
  gl.search(problem, got);
  EXPECT_EQ(got.index.size(), want.index.size());
  EXPECT_EQ(got.offset.size(), want.offset.size());
  size_t wrong = 0;
  std::ostringstream first;
  for (size_t c = 0; c < std::min(want.index.size(), got.index.size()); ++c) {
    if (got.index[c] == want.index[c] && same_bits(got.offset[c], want.offset[c])) continue;
    if (wrong++ < 5)
      first << "  cell " << c << " (group " << c / problem.num_normals << ", normal " << c % problem.num_normals << "): got "
            << got.index[c] << " / " << got.offset[c] << ", want " << want.index[c] << " / " << want.offset[c] << "\n";
  }
  EXPECT_EQ(wrong, 0u) << gl.name() << " differs from the reference in " << wrong << " cells:\n" << first.str();
  const GlSearchStats* stats = gl_search_stats(gl);
  EXPECT_NE(stats, nullptr);
  return stats ? *stats : GlSearchStats{};
}

class GlSearchTest : public ::testing::TestWithParam<GlCombo> {};

TEST_P(GlSearchTest, RandomCloudMatchesAndTheGpuDecidesNearlyEveryCell) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  const GlSearchStats stats = expect_same_as_reference(*search, gaussian_cloud(20011, 26, 1));
  // A meaningful sample: the float pass, not the CPU rescan, must have found these answers.
  EXPECT_EQ(stats.cells, 26u);
  EXPECT_GE(stats.certain, 24u) << "rescanned " << stats.rescanned;
}

TEST_P(GlSearchTest, IntegerGridFullOfExactTiesTakesTheLowestIndex) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  const GlSearchStats stats = expect_same_as_reference(*search, integer_grid(8, 2));
  EXPECT_GT(stats.rescanned, 0u) << "the tie path was not exercised";
}

TEST_P(GlSearchTest, CloudFarFromTheOriginMatches) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  // Float cannot even tell these points apart before centring (ulp of 3e7 is 2).
  expect_same_as_reference(*search, gaussian_cloud(5003, 26, 3, glm::dvec3(1e6 + 0.5, -3e7, 12345.678), 0.25));
}

TEST_P(GlSearchTest, NearTiesBelowFloatResolutionAreResolvedExactly) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem p;
  // Projections on x that differ by 2^-40: equal in float, ordered in double (largest at i = 700).
  for (int i = 0; i < 1000; ++i) p.points.emplace_back(1.0 + std::ldexp(double(i < 700 ? i : 1400 - i), -40), 0.5 * (i % 3), 0.25 * (i % 5));
  p.normals = {{1, 0, 0}, {1, 1e-12, 0}, {1, 0, -1e-13}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const GlSearchStats stats = expect_same_as_reference(*search, p);
  EXPECT_GT(stats.rescanned, 0u);
}

TEST_P(GlSearchTest, EveryNormalCountOfTheThesisTable) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  for (size_t k : {6, 16, 26, 36, 46, 56, 66, 76, 86, 106, 136, 156, 186, 206}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    expect_same_as_reference(*search, gaussian_cloud(3001, k, 10 + static_cast<uint32_t>(k)));
  }
}

TEST_P(GlSearchTest, GroupSizesThatAreNotMultiplesOfTheWorkSizes) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem p = gaussian_cloud(9000, 7, 4);
  make_groups(p, {1, 0, 127, 129, 2047, 2049, 4095, 4097, 3, 0, 5000, 2}, 5);
  const GlSearchStats stats = expect_same_as_reference(*search, p);
  EXPECT_EQ(stats.cells, 12u * 7u);
}

TEST_P(GlSearchTest, ThousandsOfSmallOverlappingGroups) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem p = gaussian_cloud(50000, 26, 6);
  std::vector<size_t> sizes(1500);
  std::mt19937 rng(7);
  for (size_t& s : sizes) s = std::uniform_int_distribution<size_t>(0, 200)(rng);
  make_groups(p, sizes, 8);
  expect_same_as_reference(*search, p);
}

TEST_P(GlSearchTest, MillionPoints) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  const GlSearchStats stats = expect_same_as_reference(*search, gaussian_cloud(1000000, 16, 9));
  EXPECT_GE(stats.certain, 14u);
}

TEST_P(GlSearchTest, EmptyProblemAndEmptyGroupsGiveMinusInfinity) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem none;
  none.normals = random_normals(5, 11);
  expect_same_as_reference(*search, none);
  OwnedProblem p = gaussian_cloud(10, 5, 12);
  make_groups(p, {0, 0, 0}, 13);
  expect_same_as_reference(*search, p);
}

TEST_P(GlSearchTest, NonFinitePointsAreLeftToTheCpuForTheirGroupOnly) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem p = gaussian_cloud(400, 9, 14);
  p.points[3] = glm::dvec3(INFINITY, 0, 0);
  p.points[7] = glm::dvec3(0, NAN, 0);
  p.group_begin = {0, 100, 400};
  p.members.resize(400);
  std::iota(p.members.begin(), p.members.end(), 0u);
  const GlSearchStats stats = expect_same_as_reference(*search, p);
  EXPECT_EQ(stats.cpu_groups, 1u);
}

TEST_P(GlSearchTest, ReusedSearchGivesFreshAnswersForEveryProblem) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  // Big, then small, then big again: no state of one problem may leak into the next.
  expect_same_as_reference(*search, gaussian_cloud(30000, 40, 15));
  expect_same_as_reference(*search, gaussian_cloud(17, 3, 16));
  expect_same_as_reference(*search, gaussian_cloud(30000, 40, 17, glm::dvec3(5, 5, 5)));
}

TEST_P(GlSearchTest, MalformedProblemThrowsInputError) {
  KCBP_GL_SEARCH_OR_RETURN(search, GetParam());
  OwnedProblem p = gaussian_cloud(10, 3, 18);
  p.group_begin = {0, 5, 11};  // member 10 of 10 points
  p.members = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  SupportResult out;
  EXPECT_THROW(search->search(p.view(), out), InputError);
}

INSTANTIATE_TEST_SUITE_P(AllBackendsAllContexts, GlSearchTest, ::testing::ValuesIn(all_gl_combos()), combo_test_name);

}  // namespace
}  // namespace kcbp::test
