// generate_demos: writes the synthetic demonstration families of tests/skills/demo_shapes.hpp as
// CSV files (columns t, x, y[, z], or t, qw, qx, qy, qz with --quaternion) for `segue fit`.
// Independent of the segue tool and of any data set.
//
// usage: generate_demos OUT_DIR [--shape NAME|all] [--demos N] [--samples N] [--seed N]
//                               [--noise SIGMA] [--duration S] [--quaternion]
// writes OUT_DIR/<shape>_<k>.csv (k = 0..N-1)
#include "demo_shapes.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace segue::skills_test;

int main(int argc, char **argv) {
   if (argc < 2 || argv[1][0] == '-') {
      std::fprintf(stderr, "usage: generate_demos OUT_DIR [--shape NAME|all] [--demos N] "
                           "[--samples N] [--seed N] [--noise SIGMA] [--duration S] "
                           "[--quaternion]\n");
      return 2;
   }
   const std::string dir = argv[1];
   std::string       shape = "all";
   FamilyOptions     o;
   bool              quaternion = false;
   for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      const char       *v = i + 1 < argc ? argv[i + 1] : nullptr;
      if (a == "--quaternion") {
         quaternion = true;
         continue;
      }
      if (v == nullptr) {
         std::fprintf(stderr, "generate_demos: %s needs a value\n", a.c_str());
         return 2;
      }
      ++i;
      if (a == "--shape")
         shape = v;
      else if (a == "--demos")
         o.demos = std::size_t(std::atoi(v));
      else if (a == "--samples")
         o.samples = std::size_t(std::atoi(v));
      else if (a == "--seed")
         o.seed = unsigned(std::atoi(v));
      else if (a == "--noise")
         o.noise = std::atof(v);
      else if (a == "--duration")
         o.duration = std::atof(v);
      else {
         std::fprintf(stderr, "generate_demos: unknown option %s\n", a.c_str());
         return 2;
      }
   }
   std::vector<std::string> names;
   if (shape == "all") {
      names = shapes_2d();
      names.insert(names.end(), shapes_3d().begin(), shapes_3d().end());
      names.insert(names.end(), shapes_nonmonotone().begin(), shapes_nonmonotone().end());
   } else {
      names = {shape};
   }
   for (const auto &name : names) {
      const auto demos =
          quaternion ? make_quaternion_family(name, o, {1.0, 0.0, 0.0, 0.0}) : make_family(name, o);
      for (std::size_t k = 0; k < demos.size(); ++k) {
         const std::string path = dir + "/" + name + "_" + std::to_string(k) + ".csv";
         FILE             *f = std::fopen(path.c_str(), "w");
         if (f == nullptr) {
            std::fprintf(stderr, "generate_demos: cannot write %s\n", path.c_str());
            return 1;
         }
         const auto &d = demos[k];
         std::fputs(quaternion ? "t,qw,qx,qy,qz\n" : (d.dim == 2 ? "t,x,y\n" : "t,x,y,z\n"), f);
         for (std::size_t i = 0; i < d.size(); ++i) {
            std::fprintf(f, "%.9g", d.time[i]);
            for (std::size_t c = 0; c < d.dim; ++c)
               std::fprintf(f, ",%.12g", d.at(i, c));
            std::fputs("\n", f);
         }
         std::fclose(f);
      }
   }
   return 0;
}
