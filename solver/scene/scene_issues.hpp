#pragma once
// The problems the typed scene's cross-key checks find (scene.cpp and the
// section files beside it), one InputIssue each, named by the key: with the
// file, line and value where the scene gave it.

#include "scene.hpp"
#include "solver/errors.hpp"

#include <string>
#include <vector>

namespace millsim::scene {

class SceneIssues {
public:
  explicit SceneIssues(const ResolvedScene& scene) : scene_(scene) {}

  // The value at `path` is wrong (or, when the scene has none, missing).
  void fail(const std::string& path, std::string problem) { issues_.push_back(scene_.issue(path, std::move(problem))); }
  // Nothing at `path` (a key or a table) where something is needed.
  void missing(const std::string& path, std::string problem)
  {
    issues_.push_back({scene_.file, 0, path, "", std::move(problem)});
  }
  // A key that only makes sense under `condition`, given anyway.
  void only_for(const std::string& path, const std::string& condition)
  {
    if (scene_.has(path)) fail(path, "expected only " + condition);
  }
  // A key that `condition` needs, not given.
  void require(const std::string& path, const std::string& condition)
  {
    if (!scene_.has(path)) missing(path, "expected " + condition);
  }

  bool empty() const { return issues_.empty(); }
  const std::vector<InputIssue>& list() const { return issues_; }

private:
  const ResolvedScene& scene_;
  std::vector<InputIssue> issues_;
};

}  // namespace millsim::scene
