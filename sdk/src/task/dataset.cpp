#include "segue/task/dataset.hpp"

#include "segue/task/errors.hpp"
#include "segue/task/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace segue::task {

namespace {

// Line number in the file of data row r.
int line_of(const CsvTable &table, long row) {
   return table.lines[std::size_t(row)];
}

struct Columns {
   int                           phase;
   std::vector<std::vector<int>> quantity; // per manifest quantity: its columns
};

Columns
check_demonstration(const Manifest &m, const DemonstrationEntry &demo, const CsvTable &table) {
   // A column the manifest names and the file lacks: the error names both places, and suggests
   // only a column the manifest does not map already ('ori_y' missing is no typo of 'ori_x').
   std::vector<std::string> mapped{demo.phase_column};
   for (const auto &[quantity, names] : demo.columns)
      mapped.insert(mapped.end(), names.begin(), names.end());
   const auto column = [&](const std::string &name, const std::string &where) {
      const auto found = std::find(table.columns.begin(), table.columns.end(), name);
      if (found != table.columns.end())
         return int(found - table.columns.begin());
      std::vector<std::string> unmapped;
      for (const auto &candidate : table.columns)
         if (std::find(mapped.begin(), mapped.end(), candidate) == mapped.end())
            unmapped.push_back(candidate);
      const std::string hint = closest_match(name, unmapped);
      throw InputError(fmt::format("{}: {}: column '{}': no such column{}", table.file, where, name,
                                   hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)));
   };
   Columns c;
   c.phase = column(demo.phase_column, fmt::format("{} {}", m.file, demo.pointer));
   for (const auto &q : m.quantities) {
      std::vector<int> cols;
      for (const auto &name : demo.columns.at(q.spec.name))
         cols.push_back(column(
             name, fmt::format("{} {}, the columns of '{}'", m.file, demo.pointer, q.spec.name)));
      c.quantity.push_back(std::move(cols));
   }
   const long rows = table.rows.rows();
   if (rows < 3)
      throw InputError(fmt::format("{}: {} data rows, at least 3 are needed", table.file, rows));
   for (long r = 0; r < rows; ++r) {
      const double s = table.rows(r, c.phase);
      if (s < 0.0 || s > 1.0)
         throw InputError(fmt::format("{}: line {}: column '{}': phase {} is outside [0, 1]",
                                      table.file, line_of(table, r), demo.phase_column, s));
      if (r > 0 && !(s > table.rows(r - 1, c.phase)))
         throw InputError(fmt::format(
             "{}: line {}: column '{}': the phase must increase strictly ({} after {})", table.file,
             line_of(table, r), demo.phase_column, s, table.rows(r - 1, c.phase)));
      for (std::size_t qi = 0; qi < m.quantities.size(); ++qi) {
         const auto &spec = m.quantities[qi].spec;
         if (spec.geometry == Geometry::euclidean)
            continue;
         double norm2 = 0.0;
         for (int col : c.quantity[qi])
            norm2 += table.rows(r, col) * table.rows(r, col);
         if (std::abs(std::sqrt(norm2) - 1.0) > 1e-6)
            throw InputError(fmt::format("{}: line {}: quantity '{}' is {} but its norm is {:.9g}",
                                         table.file, line_of(table, r), spec.name,
                                         to_string(spec.geometry), std::sqrt(norm2)));
      }
   }
   return c;
}

// The skills created in a demonstration's own set-up (its variables), or none when it has none.
std::vector<std::unique_ptr<host::SkillInstance>> skills_of_setup(Task                     &task,
                                                                  const DemonstrationEntry &demo) {
   std::vector<std::unique_ptr<host::SkillInstance>> skills;
   if (demo.variables.empty())
      return skills;
   const Manifest &m = task.manifest;
   Variables       values = m.variables;
   for (const auto &[name, value] : demo.variables)
      values[name] = value;
   const Manifest setup = with_variables(m, values);
   for (std::size_t k = 0; k < setup.skills.size(); ++k) {
      skills.push_back(create_skill(task, setup, setup.skills[k]));
      const auto &theirs = skills.back()->info(), &ours = task.skills[k]->info();
      if (theirs.state_size() != ours.state_size() || theirs.output_size() != ours.output_size())
         throw InputError(fmt::format("{}: {}/variables: skill '{}' has other channel sizes in "
                                      "this set-up than in the task's",
                                      m.file, demo.pointer, setup.skills[k].name));
   }
   return skills;
}

} // namespace

std::vector<train::Sample> to_samples(const Dataset &data) {
   std::vector<train::Sample> samples(data.phase.size());
   for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i] = {data.phase[i], data.z_hat.col(long(i)), data.z_tilde.col(long(i)), {}, {}};
      if (data.y_lower.cols() > 0) {
         samples[i].y_lower = data.y_lower.col(long(i));
         samples[i].y_upper = data.y_upper.col(long(i));
      }
   }
   return samples;
}

Dataset build_dataset(Task &task) {
   const Manifest    &m = task.manifest;
   const BlendLayout &layout = task.layout;
   if (!m.training)
      throw InputError(fmt::format("{}: /training: the manifest has no training section", m.file));
   const TrainingEntry &training = *m.training;
   Dataset              data;
   std::vector<Columns> columns;
   long                 total = 0;
   for (const auto &demo : training.demonstrations) {
      data.tables.push_back(read_csv(demo.file));
      columns.push_back(check_demonstration(m, demo, data.tables.back()));
      total += data.tables.back().rows.rows() - 1;
   }
   data.z_hat.resize(layout.n_z, total);
   data.z_tilde.resize(layout.n_z, total);
   data.phase.reserve(std::size_t(total));
   const bool bounded =
       training.bounds && std::any_of(m.quantities.begin(), m.quantities.end(),
                                      [](const QuantityEntry &q) { return !q.lower.empty(); });
   if (bounded) {
      data.y_lower.setConstant(layout.n_y, total, -std::numeric_limits<double>::infinity());
      data.y_upper.setConstant(layout.n_y, total, std::numeric_limits<double>::infinity());
   }

   const double                 dt = m.execution.dt;
   std::vector<Eigen::VectorXd> previous(layout.quantities.size()),
       current(layout.quantities.size());
   Eigen::VectorXd step_tangent;
   long            sample = 0;
   for (std::size_t d = 0; d < data.tables.size(); ++d) {
      const auto                        &table = data.tables[d];
      const auto                        &cols = columns[d];
      const auto                         own = skills_of_setup(task, training.demonstrations[d]);
      std::vector<host::SkillInstance *> skills;
      for (std::size_t k = 0; k < task.skills.size(); ++k)
         skills.push_back(own.empty() ? task.skills[k].get() : own[k].get());
      for (auto *instance : skills)
         instance->reset(); // every demonstration starts afresh
      for (long r = 1; r < table.rows.rows(); ++r, ++sample) {
         const double s = table.rows(r, cols.phase);
         data.phase.push_back(s);
         for (std::size_t qi = 0; qi < layout.quantities.size(); ++qi) {
            const auto &q = layout.quantities[qi];
            previous[qi].resize(q.dim);
            current[qi].resize(q.dim);
            for (int i = 0; i < q.dim; ++i) {
               previous[qi][i] = table.rows(r - 1, cols.quantity[qi][std::size_t(i)]);
               current[qi][i] = table.rows(r, cols.quantity[qi][std::size_t(i)]);
            }
            step_tangent.resize(q.tangent_dim);
            log_map(q.geometry, previous[qi], current[qi], step_tangent);
            for (int c : q.channels)
               data.z_tilde.col(sample).segment(layout.channels[c].z_offset, q.tangent_dim) =
                   step_tangent;
            const auto &entry = m.quantities[std::size_t(m.quantity_index(q.name))];
            if (bounded && !entry.lower.empty())
               for (int i = 0; i < q.dim; ++i) { // euclidean: value index = tangent index
                  data.y_lower(q.y_offset + i, sample) =
                      entry.lower[std::size_t(i)] - previous[qi][i];
                  data.y_upper(q.y_offset + i, sample) =
                      entry.upper[std::size_t(i)] - previous[qi][i];
               }
         }
         for (std::size_t k = 0; k < layout.skills.size(); ++k) {
            const auto     &skill = layout.skills[k];
            Eigen::VectorXd state(skill.state_size), out(skill.output_size);
            for (int c : skill.channels) {
               const auto &ch = layout.channels[c];
               state.segment(ch.state_offset, ch.dim) = previous[std::size_t(ch.quantity)];
            }
            auto &instance = *skills[k];
            if (instance.evaluate(state.data(), int(state.size()), s, double(r) * dt, dt,
                                  out.data(), int(out.size())) != SEGUE_OK)
               throw PluginFailure(fmt::format("{}: line {}: skill '{}' ({}) failed: {}",
                                               table.file, line_of(table, r), skill.name,
                                               m.skills[k].plugin, instance.last_error()));
            for (int c : skill.channels) {
               const auto &ch = layout.channels[c];
               desired_displacement(ch, layout.quantities[std::size_t(ch.quantity)].geometry,
                                    previous[std::size_t(ch.quantity)],
                                    out.segment(ch.output_offset, ch.output_size), training.gain,
                                    dt,
                                    data.z_hat.col(sample).segment(ch.z_offset, ch.tangent_dim));
            }
         }
      }
   }
   return data;
}

} // namespace segue::task
