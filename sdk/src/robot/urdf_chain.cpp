#include "segue/robot/urdf_chain.hpp"

#include "segue/files/files.hpp"

#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <fmt/format.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <sstream>

#include <sys/stat.h>

namespace segue::robot {

struct UrdfChain::Chains {
   std::vector<KDL::Chain> chains;
};

namespace {

// urdfdom tells why a parse failed only through console_bridge, whose handler is process-wide:
// collect the messages of one parse under a lock, then put the previous handler back.
class ParseLog final : public console_bridge::OutputHandler {
 public:
   void log(const std::string &text, console_bridge::LogLevel level, const char *, int) override {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
         messages.push_back(text);
   }
   std::vector<std::string> messages;
};

std::mutex console_bridge_mutex;

urdf::ModelInterfaceSharedPtr parse(const std::string &text, const std::string &source) {
   ParseLog                      log;
   urdf::ModelInterfaceSharedPtr model;
   std::string                   thrown;
   {
      const std::lock_guard lock(console_bridge_mutex);
      console_bridge::useOutputHandler(&log);
      try {
         model = urdf::parseURDF(text);
      } catch (const std::exception &e) {
         thrown = e.what();
      }
      console_bridge::restorePreviousOutputHandler();
   }
   if (!model) {
      std::string why = thrown;
      for (const std::string &m : log.messages)
         why += (why.empty() ? "" : "; ") + m;
      throw UrdfError("", fmt::format("{}: not a valid URDF ({}); check the XML against "
                                      "http://wiki.ros.org/urdf/XML",
                                      source, why.empty() ? "urdfdom gave no reason" : why));
   }
   return model;
}

std::size_t edit_distance(const std::string &a, const std::string &b) {
   std::vector<std::size_t> row(b.size() + 1);
   for (std::size_t j = 0; j <= b.size(); ++j)
      row[j] = j;
   for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
         const std::size_t up = row[j];
         row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
         diagonal = up;
      }
   }
   return row[b.size()];
}

// "closest: a, b, c (of N)" — the names most like `name`, to suggest a fix.
std::string closest(const std::string &name, std::vector<std::string> candidates) {
   std::stable_sort(candidates.begin(), candidates.end(),
                    [&](const std::string &a, const std::string &b) {
                       return edit_distance(name, a) < edit_distance(name, b);
                    });
   const std::size_t shown = std::min<std::size_t>(candidates.size(), 8);
   std::string       list;
   for (std::size_t i = 0; i < shown; ++i)
      list += (i ? ", " : "") + candidates[i];
   return candidates.size() > shown ? fmt::format("{}, ... ({} in all)", list, candidates.size())
                                    : list;
}

std::vector<std::string> link_names(const urdf::ModelInterface &model) {
   std::vector<std::string> names;
   for (const auto &[name, link] : model.links_)
      names.push_back(name);
   return names;
}

KDL::Frame to_kdl(const urdf::Pose &pose) {
   return KDL::Frame(KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z,
                                               pose.rotation.w),
                     KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

const char *type_name(int type) {
   switch (type) {
   case urdf::Joint::REVOLUTE:
      return "revolute";
   case urdf::Joint::CONTINUOUS:
      return "continuous";
   case urdf::Joint::PRISMATIC:
      return "prismatic";
   case urdf::Joint::FLOATING:
      return "floating";
   case urdf::Joint::PLANAR:
      return "planar";
   case urdf::Joint::FIXED:
      return "fixed";
   default:
      return "unknown";
   }
}

// The segment a URDF joint and its child link make: KDL's pose(q) = F·Rot(axis, q) (or
// F·Trans(axis·q)) with F the joint's origin in the parent link, the URDF convention.
KDL::Segment segment(const urdf::Joint &joint, const std::string &field) {
   const KDL::Frame  origin = to_kdl(joint.parent_to_joint_origin_transform);
   const KDL::Vector local(joint.axis.x, joint.axis.y, joint.axis.z);
   if (joint.mimic)
      throw UrdfError(field, fmt::format("joint '{}' mimics '{}': mimic joints are not supported; "
                                         "end the chain before it",
                                         joint.name, joint.mimic->joint_name));
   switch (joint.type) {
   case urdf::Joint::FIXED:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::Fixed), origin);
   case urdf::Joint::REVOLUTE:
   case urdf::Joint::CONTINUOUS:
   case urdf::Joint::PRISMATIC: {
      if (!(local.Norm() > 1e-9))
         throw UrdfError(field, fmt::format("joint '{}' has a zero axis", joint.name));
      const auto type =
          joint.type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
      return KDL::Segment(joint.child_link_name,
                          KDL::Joint(joint.name, origin.p, origin.M * (local / local.Norm()), type),
                          origin);
   }
   default:
      throw UrdfError(field, fmt::format("joint '{}' is {}: only revolute, continuous, prismatic "
                                         "and fixed joints can be on a chain",
                                         joint.name, type_name(joint.type)));
   }
}

JointLimits
joint_limits(const urdf::Joint &joint, const UrdfOptions &options, const std::string &field) {
   JointLimits l;
   const bool  has = bool(joint.limits);
   l.velocity =
       has && joint.limits->velocity > 0.0 ? joint.limits->velocity : options.default_velocity;
   if (joint.type == urdf::Joint::CONTINUOUS) {
      l.lower = -options.continuous_range;
      l.upper = options.continuous_range;
   } else if (has) { // urdfdom requires <limit> on revolute and prismatic joints
      l.lower = joint.limits->lower;
      l.upper = joint.limits->upper;
   }
   if (!(l.lower <= l.upper))
      throw UrdfError(field, fmt::format("joint '{}': lower limit {} is above upper limit {}",
                                         joint.name, l.lower, l.upper));
   return l;
}

struct ChainSolver {
   explicit ChainSolver(const KDL::Chain &c)
       : chain(c), fk(chain), jac(chain), q(chain.getNrOfJoints()), links(chain.getNrOfSegments()),
         J(chain.getNrOfJoints()) {}
   KDL::Chain                      chain; // the solvers keep a reference to it
   KDL::ChainFkSolverPos_recursive fk;
   KDL::ChainJntToJacSolver        jac;
   KDL::JntArray                   q;
   std::vector<KDL::Frame>         links; // frame of segment i's link, from forward()
   KDL::Jacobian                   J;     // of the segment count in UrdfCache::jacobian_of
};

struct UrdfCache final : KinematicsCache {
   // Solvers hold references into their ChainSolver: keep each at a fixed address.
   std::vector<std::unique_ptr<ChainSolver>> chains;
   std::vector<int> jacobian_of; // per chain: the segment count its J is for, −1 after forward()
};

} // namespace

UrdfChain::UrdfChain(const std::string &urdf, const UrdfOptions &options, std::string source) {
   const urdf::ModelInterfaceSharedPtr model = parse(urdf, source);
   robot_name_ = model->getName();
   base_ = options.base;
   if (!model->getLink(base_))
      throw UrdfError("base", fmt::format("'{}' is not a link of {} (closest: {})", base_, source,
                                          closest(base_, link_names(*model))));
   if (options.tips.empty())
      throw UrdfError("chains", "give at least one tip link");
   if (!(options.default_velocity > 0.0) || !(options.continuous_range > 0.0))
      throw UrdfError("", "the default velocity limit and the continuous range must be positive");

   auto kdl = std::make_unique<Chains>();
   frames_.push_back({base_, 0, 0});
   for (std::size_t c = 0; c < options.tips.size(); ++c) {
      const std::string &tip = options.tips[c];
      const std::string  field = fmt::format("chains/{}/tip", c);
      if (!model->getLink(tip))
         throw UrdfError(field, fmt::format("'{}' is not a link of {} (closest: {})", tip, source,
                                            closest(tip, link_names(*model))));
      // Walk up from the tip: the joints base → tip, reversed.
      std::vector<urdf::JointConstSharedPtr> path;
      std::vector<std::string>               ancestors;
      for (urdf::LinkConstSharedPtr link = model->getLink(tip); link->name != base_;) {
         ancestors.push_back(link->name);
         if (!link->parent_joint) {
            std::string up;
            for (auto it = ancestors.rbegin(); it != ancestors.rend(); ++it)
               up += (up.empty() ? "" : " → ") + *it;
            throw UrdfError(
                field,
                fmt::format("'{}' is not below the base link '{}' in {} (from the root: {}); "
                            "choose a base on that path",
                            tip, base_, source, up));
         }
         path.push_back(link->parent_joint);
         link = model->getLink(link->parent_joint->parent_link_name);
      }
      if (path.empty())
         throw UrdfError(field, fmt::format("the tip '{}' is the base link itself", tip));
      std::reverse(path.begin(), path.end());

      KDL::Chain       chain;
      std::vector<int> q_index;
      for (const auto &joint : path) {
         chain.addSegment(segment(*joint, field));
         if (joint->type == urdf::Joint::FIXED)
            continue;
         const auto known = std::find(joint_names_.begin(), joint_names_.end(), joint->name);
         if (known != joint_names_.end()) { // shared with an earlier chain
            q_index.push_back(int(known - joint_names_.begin()));
            continue;
         }
         q_index.push_back(int(joint_names_.size()));
         joint_names_.push_back(joint->name);
         limits_.push_back(joint_limits(*joint, options, field));
      }
      if (q_index.empty())
         throw UrdfError(field,
                         fmt::format("the chain '{}' → '{}' has no moving joint", base_, tip));
      for (std::size_t s = 0; s < path.size(); ++s) {
         const std::string &link = path[s]->child_link_name;
         if (std::none_of(frames_.begin(), frames_.end(),
                          [&](const Frame &f) { return f.link == link; }))
            frames_.push_back({link, int(c), int(s + 1)});
      }
      std::vector<int> links{0};
      for (const auto &joint : path)
         links.push_back(
             int(std::find_if(frames_.begin(), frames_.end(),
                              [&](const Frame &f) { return f.link == joint->child_link_name; }) -
                 frames_.begin()));
      chain_frames_.push_back(std::move(links));
      kdl->chains.push_back(std::move(chain));
      chains_.push_back(std::move(q_index));
   }
   for (std::size_t e = 0; e < options.extra_joints.size(); ++e) {
      const ExtraJoint &extra = options.extra_joints[e];
      const std::string field = fmt::format("extra_joints/{}", e);
      if (extra.name.empty() ||
          std::find(joint_names_.begin(), joint_names_.end(), extra.name) != joint_names_.end())
         throw UrdfError(field,
                         fmt::format("'{}' is empty or already a joint of the chains", extra.name));
      joint_names_.push_back(extra.name);
      limits_.push_back(extra.limits);
   }
   for (const Frame &f : frames_)
      frame_names_.push_back(f.link);
   for (const LinkAlias &alias : options.frames) {
      const std::string field = "frames/" + alias.name;
      if (alias.name.empty())
         throw UrdfError("frames", "a frame alias has an empty name");
      if (std::find(frame_names_.begin(), frame_names_.end(), alias.name) != frame_names_.end())
         throw UrdfError(field, fmt::format("'{}' is already a frame name", alias.name));
      const auto target = std::find_if(frames_.begin(), frames_.end(),
                                       [&](const Frame &f) { return f.link == alias.link; });
      if (target == frames_.end()) {
         std::vector<std::string> links;
         for (const Frame &f : frames_)
            links.push_back(f.link);
         throw UrdfError(field, fmt::format("'{}' is not a link of the chains (closest: {})",
                                            alias.link, closest(alias.link, links)));
      }
      const Frame copy = *target;
      frames_.push_back(copy);
      frame_names_.push_back(alias.name);
   }
   kdl_ = std::move(kdl);
}

UrdfChain::~UrdfChain() = default;

std::shared_ptr<UrdfChain> UrdfChain::load(const std::filesystem::path &file,
                                           const UrdfOptions           &options) {
   std::string text;
   try {
      text = files::read_input(file.string(), "a URDF file");
   } catch (const files::FileError &e) {
      // A missing file keeps its own wording; a FIFO, device or huge file says what it is.
      struct stat st {};
      if (::stat(file.c_str(), &st) != 0)
         throw UrdfError(
             "file", fmt::format("cannot read the URDF file '{}' (does it exist?)", file.string()));
      throw UrdfError("file", e.what());
   }
   return std::make_shared<UrdfChain>(text, options, file.string());
}

const std::vector<int> &UrdfChain::chain_joints(int chain) const noexcept {
   return chains_[std::size_t(chain)];
}
const std::vector<int> &UrdfChain::chain_frames(int chain) const noexcept {
   return chain_frames_[std::size_t(chain)];
}
int UrdfChain::frame_chain(int frame) const noexcept {
   return frames_[std::size_t(frame)].chain;
}
const std::string &UrdfChain::frame_link(int frame) const noexcept {
   return frames_[std::size_t(frame)].link;
}

std::unique_ptr<KinematicsCache> UrdfChain::make_cache() const {
   auto cache = std::make_unique<UrdfCache>();
   for (const KDL::Chain &chain : kdl_->chains)
      cache->chains.push_back(std::make_unique<ChainSolver>(chain));
   cache->jacobian_of.assign(kdl_->chains.size(), -1);
   return cache;
}

void UrdfChain::forward(const Eigen::Ref<const Eigen::VectorXd> &q,
                        KinematicsCache                         &cache) const noexcept {
   auto &c = static_cast<UrdfCache &>(cache);
   for (std::size_t k = 0; k < c.chains.size(); ++k) {
      ChainSolver &s = *c.chains[k];
      const auto  &index = chains_[k];
      for (std::size_t j = 0; j < index.size(); ++j)
         s.q(unsigned(j)) = q[index[j]];
      s.fk.JntToCart(s.q, s.links);
      c.jacobian_of[k] = -1;
   }
}

namespace {

// KDL's Jacobian of `segments` (0: the base) on the cache's chain, kept for the next query (the
// position and orientation rows of a frame are usually asked for in turn).
const KDL::Jacobian &jacobian(const KinematicsCache &cache, int chain, int segments) noexcept {
   // The cache is the caller's per-loop scratch: a query may fill its Jacobian slot.
   auto        &c = const_cast<UrdfCache &>(static_cast<const UrdfCache &>(cache));
   ChainSolver &s = *c.chains[std::size_t(chain)];
   if (c.jacobian_of[std::size_t(chain)] != segments) {
      s.jac.JntToJac(s.q, s.J, segments);
      c.jacobian_of[std::size_t(chain)] = segments;
   }
   return s.J;
}

} // namespace

void UrdfChain::frame_position(const KinematicsCache      &cache,
                               int                         frame,
                               Eigen::Ref<Eigen::VectorXd> out) const noexcept {
   const Frame &f = frames_[std::size_t(frame)];
   if (f.segments == 0) {
      out.setZero();
      return;
   }
   const KDL::Vector &p = static_cast<const UrdfCache &>(cache)
                              .chains[std::size_t(f.chain)]
                              ->links[std::size_t(f.segments - 1)]
                              .p;
   out << p.x(), p.y(), p.z();
}

void UrdfChain::frame_orientation(const KinematicsCache      &cache,
                                  int                         frame,
                                  Eigen::Ref<Eigen::VectorXd> out) const noexcept {
   const Frame &f = frames_[std::size_t(frame)];
   if (f.segments == 0) {
      out << 1.0, 0.0, 0.0, 0.0;
      return;
   }
   const KDL::Rotation &R = static_cast<const UrdfCache &>(cache)
                                .chains[std::size_t(f.chain)]
                                ->links[std::size_t(f.segments - 1)]
                                .M;
   const Eigen::Quaterniond quaternion(
       Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data));
   const double sign = quaternion.w() < 0.0 ? -1.0 : 1.0;
   out << sign * quaternion.w(), sign * quaternion.x(), sign * quaternion.y(),
       sign * quaternion.z();
}

void UrdfChain::position_jacobian(const KinematicsCache      &cache,
                                  int                         frame,
                                  Eigen::Ref<Eigen::MatrixXd> J) const noexcept {
   const Frame         &f = frames_[std::size_t(frame)];
   const KDL::Jacobian &kdl = jacobian(cache, f.chain, f.segments);
   const auto          &index = chains_[std::size_t(f.chain)];
   J.setZero();
   for (std::size_t j = 0; j < index.size(); ++j)
      J.col(index[j]) = kdl.data.block<3, 1>(0, Eigen::Index(j));
}

void UrdfChain::orientation_jacobian(const KinematicsCache      &cache,
                                     int                         frame,
                                     Eigen::Ref<Eigen::MatrixXd> J) const noexcept {
   const Frame         &f = frames_[std::size_t(frame)];
   const KDL::Jacobian &kdl = jacobian(cache, f.chain, f.segments);
   const auto          &index = chains_[std::size_t(f.chain)];
   J.setZero();
   for (std::size_t j = 0; j < index.size(); ++j)
      J.col(index[j]) = kdl.data.block<3, 1>(3, Eigen::Index(j));
}

} // namespace segue::robot
