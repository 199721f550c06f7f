#include "segue/compose/blend_layout.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include <map>
#include <numeric>
#include <unordered_map>

namespace segue {

int BlendLayout::quantity_index(const std::string &name) const {
   for (std::size_t i = 0; i < quantities.size(); ++i)
      if (quantities[i].name == name)
         return int(i);
   return -1;
}

int BlendLayout::skill_index(const std::string &name) const {
   for (std::size_t i = 0; i < skills.size(); ++i)
      if (skills[i].name == name)
         return int(i);
   return -1;
}

void BlendLayout::project(const Eigen::Ref<const Eigen::VectorXd> &u,
                          Eigen::Ref<Eigen::VectorXd>              out) const noexcept {
   for (const auto &q : quantities) {
      const double share = 1.0 / double(q.channels.size());
      for (int i = 0; i < q.tangent_dim; ++i) {
         double mean = 0.0;
         for (int c : q.channels)
            mean += share * u[channels[std::size_t(c)].z_offset + i];
         for (int c : q.channels)
            out[channels[std::size_t(c)].z_offset + i] = mean;
      }
   }
}

Eigen::MatrixXd BlendLayout::dense_projector() const {
   Eigen::MatrixXd Pi = Eigen::MatrixXd::Zero(n_z, n_z);
   for (const auto &q : quantities) {
      const double share = 1.0 / double(q.channels.size());
      for (int a : q.channels)
         for (int b : q.channels)
            for (int i = 0; i < q.tangent_dim; ++i)
               Pi(channels[std::size_t(a)].z_offset + i, channels[std::size_t(b)].z_offset + i) =
                   share;
   }
   return Pi;
}

int output_size(Geometry geometry, int dim, Level level) noexcept {
   return level == Level::target ? dim : tangent_dim(geometry, dim);
}

void desired_displacement(const BlendLayout::Channel              &channel,
                          Geometry                                 geometry,
                          const Eigen::Ref<const Eigen::VectorXd> &current,
                          const Eigen::Ref<const Eigen::VectorXd> &output,
                          double                                   gain,
                          double                                   dt,
                          Eigen::Ref<Eigen::VectorXd>              out) noexcept {
   if (channel.level == Level::velocity) {
      out = dt * output;
   } else {
      log_map(geometry, current, output, out);
      out *= gain;
   }
}

namespace {

int find_root(std::vector<int> &parent, int i) {
   while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
   return i;
}

} // namespace

BlendLayout compose(const std::vector<QuantitySpec> &quantities,
                    const std::vector<SkillSpec>    &skills) {
   BlendLayout layout;
   if (skills.empty())
      throw CompositionError("the task has no skill");
   // Names → indices: the look-ups below are per skill and channel (linear searches were O(N²)).
   std::unordered_map<std::string, int> quantity_of, skill_of;
   for (const auto &q : quantities) {
      if (!valid_dimension(q.geometry, q.dim))
         throw CompositionError(
             fmt::format("quantity '{}': dimension {} is not valid for geometry {}", q.name, q.dim,
                         to_string(q.geometry)));
      if (!quantity_of.emplace(q.name, int(layout.quantities.size())).second)
         throw CompositionError(fmt::format("quantity '{}' is declared twice", q.name));
      layout.quantities.push_back(
          {q.name, q.geometry, q.dim, tangent_dim(q.geometry, q.dim), 0, {}});
   }
   int y = 0;
   for (auto &q : layout.quantities) {
      q.y_offset = y;
      y += q.tangent_dim;
   }
   layout.n_y = y;

   int z = 0;
   for (std::size_t k = 0; k < skills.size(); ++k) {
      const auto &spec = skills[k];
      if (spec.channels.empty())
         throw CompositionError(fmt::format("skill '{}' has no bound channel", spec.name));
      if (!skill_of.emplace(spec.name, int(k)).second)
         throw CompositionError(fmt::format("skill name '{}' is used twice", spec.name));
      BlendLayout::Skill skill{spec.name, z, 0, spec.group, 0, 0, {}};
      for (const auto &c : spec.channels) {
         const auto found = quantity_of.find(c.quantity);
         const int  qi = found == quantity_of.end() ? -1 : found->second;
         if (qi < 0)
            throw CompositionError(
                fmt::format("skill '{}' channel '{}' is bound to undeclared quantity '{}'",
                            spec.name, c.name, c.quantity));
         auto &q = layout.quantities[qi];
         if (c.geometry != q.geometry || c.dim != q.dim)
            throw CompositionError(fmt::format("skill '{}' channel '{}' is {} of dimension {}, but "
                                               "quantity '{}' is {} of dimension {}",
                                               spec.name, c.name, to_string(c.geometry), c.dim,
                                               q.name, to_string(q.geometry), q.dim));
         for (int other : skill.channels)
            if (layout.channels[other].quantity == qi)
               throw CompositionError(
                   fmt::format("skill '{}' binds quantity '{}' twice", spec.name, q.name));
         BlendLayout::Channel ch{int(k),
                                 qi,
                                 c.level,
                                 c.dim,
                                 q.tangent_dim,
                                 z,
                                 skill.state_size,
                                 skill.output_size,
                                 output_size(c.geometry, c.dim, c.level)};
         z += ch.tangent_dim;
         skill.state_size += ch.dim;
         skill.output_size += ch.output_size;
         skill.z_dim += ch.tangent_dim;
         q.channels.push_back(int(layout.channels.size()));
         skill.channels.push_back(int(layout.channels.size()));
         layout.channels.push_back(ch);
      }
      layout.skills.push_back(std::move(skill));
   }
   layout.n_z = z;
   for (const auto &q : layout.quantities)
      if (q.channels.empty())
         throw CompositionError(fmt::format("quantity '{}' is not driven by any skill", q.name));

   // Groups: explicit ones by number, the rest by connected components over shared quantities.
   const int        K = int(layout.skills.size());
   std::vector<int> parent(K);
   std::iota(parent.begin(), parent.end(), 0);
   for (const auto &q : layout.quantities) {
      int anchor = -1; // the first skill on this quantity without an explicit group
      for (int c : q.channels) {
         const int b = layout.channels[c].skill;
         if (layout.skills[b].group >= 0)
            continue;
         if (anchor < 0)
            anchor = b;
         else
            parent[find_root(parent, anchor)] = find_root(parent, b);
      }
   }
   std::map<std::pair<int, int>, int>
       group_of; // (explicit?, key) → group index, in first-seen order
   for (int k = 0; k < K; ++k) {
      auto      &skill = layout.skills[k];
      const auto key =
          skill.group >= 0 ? std::pair{1, skill.group} : std::pair{0, find_root(parent, k)};
      auto it = group_of.find(key);
      if (it == group_of.end()) {
         it = group_of.emplace(key, int(layout.groups.size())).first;
         layout.groups.emplace_back();
      }
      skill.group = it->second;
      layout.groups[it->second].push_back(k);
   }

   // Shared-variable merge z = E y and the equivalent equality rows P (eq. 4), sparse: one entry
   // per row of E, two per row of P. Π is applied by project() and never formed.
   std::vector<Eigen::Triplet<double>> e_entries, p_entries;
   e_entries.reserve(std::size_t(layout.n_z));
   p_entries.reserve(2 * std::size_t(layout.n_z - layout.n_y));
   layout.y_of_z.assign(std::size_t(layout.n_z), 0);
   int row = 0;
   for (const auto &q : layout.quantities) {
      const auto &first = layout.channels[std::size_t(q.channels.front())];
      for (int c : q.channels) {
         const auto &ch = layout.channels[std::size_t(c)];
         for (int i = 0; i < q.tangent_dim; ++i) {
            e_entries.emplace_back(ch.z_offset + i, q.y_offset + i, 1.0);
            layout.y_of_z[std::size_t(ch.z_offset + i)] = q.y_offset + i;
         }
         if (c == q.channels.front())
            continue;
         for (int i = 0; i < q.tangent_dim; ++i, ++row) {
            p_entries.emplace_back(row, ch.z_offset + i, 1.0);
            p_entries.emplace_back(row, first.z_offset + i, -1.0);
         }
      }
   }
   layout.E.resize(layout.n_z, layout.n_y);
   layout.E.setFromTriplets(e_entries.begin(), e_entries.end());
   layout.P.resize(layout.n_z - layout.n_y, layout.n_z);
   layout.P.setFromTriplets(p_entries.begin(), p_entries.end());
   return layout;
}

} // namespace segue
