// The pages of a convergence report per operator family (the Laplacian, the divergence, the
// curl, conservation): the achieved degree of the family's columns on vector monomials, the
// refinement studies of the family's operator, and the conservation and adjoint results.
#pragma once

#include "mfv/schemes/operator.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify::detail {

/// One refinement study as the report renders it: its operator, Markdown and HTML.
struct StudySection {
  Operator op = Operator::derivatives;
  std::string markdown, html;
};

/// Whether the suite has what the family pages show: a reproduction check of an operator beyond
/// the derivatives, a conservation or adjoint check, or a study of such an operator.
bool has_operator_pages(const Suite& suite, const std::vector<StudySection>& studies);

/// A page written: its title and file name without extension (.md and .html).
struct Page {
  std::string title, name;
};

/// Runs the suite's reproduction, conservation and adjoint checks and writes out_dir/<family>.md
/// and .html for every family with content; returns the pages (for the index's links) and adds
/// their files to `files`. The pages name no wall time (committed reports).
std::vector<Page> write_operator_pages(const Suite& suite, const std::vector<StudySection>& studies, const std::string& out_dir,
                                 std::vector<std::string>& files);

}  // namespace mfv::verify::detail
