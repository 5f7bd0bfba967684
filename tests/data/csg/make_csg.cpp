// Writes the CSG solids of this folder: unions and differences of boxes and
// cylinders by CGAL's corefinement, as a CSG modeller makes them (long
// flat faces, fans of slivers, some triangles of exactly zero area). Not
// part of the build; to remake them:
//   c++ -O1 -std=c++17 -DCGAL_USE_GMPXX=1 make_csg.cpp -o make_csg -lgmpxx -lgmp -lmpfr && ./make_csg DIR
// (without CGAL_USE_GMPXX the exact number type differs and so do the
// constructed points of bar3holes and gear in their last digits)
//
//   bar3holes.off  a bar with three round holes (genus 3)
//   cubeframe.off  a cube with three square tunnels (genus 5)
//   gear.off       a disc with twelve teeth and a round hole (genus 1)
//   hammer.off     a box, a long round handle and an end cap (genus 0)
//   swordlike.off  a thin blade, a guard and a round grip (genus 0)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <cmath>
#include <string>
#include <vector>
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 P;
typedef CGAL::Surface_mesh<P> M;
namespace PMP = CGAL::Polygon_mesh_processing;
M box(double x0,double y0,double z0,double x1,double y1,double z1){M m;CGAL::make_hexahedron(P(x0,y0,z0),P(x1,y0,z0),P(x1,y1,z0),P(x0,y1,z0),P(x0,y1,z1),P(x0,y0,z1),P(x1,y0,z1),P(x1,y1,z1),m);PMP::triangulate_faces(m);return m;}
// cylinder along axis (0 x, 1 y, 2 z), centre c, radius r, from a to b, n sides
M cyl(int axis,double cx,double cy,double r,double a,double b,int n){
  M m; std::vector<M::Vertex_index> bot,top;
  auto pt=[&](double u,double v,double w){ if(axis==2) return P(u,v,w); if(axis==0) return P(w,u,v); return P(u,w,v);};
  for(int i=0;i<n;i++){double t=2*M_PI*i/n; bot.push_back(m.add_vertex(pt(cx+r*cos(t),cy+r*sin(t),a))); top.push_back(m.add_vertex(pt(cx+r*cos(t),cy+r*sin(t),b)));}
  auto cb=m.add_vertex(pt(cx,cy,a)), ct=m.add_vertex(pt(cx,cy,b));
  bool flip = axis==1;
  auto F=[&](M::Vertex_index p,M::Vertex_index q,M::Vertex_index s){ if(flip) m.add_face(p,s,q); else m.add_face(p,q,s);};
  for(int i=0;i<n;i++){int j=(i+1)%n; F(bot[i],bot[j],top[j]); F(bot[i],top[j],top[i]); F(cb,bot[j],bot[i]); F(ct,top[i],top[j]);}
  return m;}
static std::string dir = ".";
void save(M& m,const std::string& f){CGAL::IO::write_polygon_mesh(dir + "/" + f,m,CGAL::parameters::stream_precision(17));}
int main(int argc, char** argv){
  if (argc > 1) dir = argv[1];
  { M a=box(0,0,0,4,1,1), b=cyl(2,2,0.5,0.3,-1,2,48); PMP::corefine_and_compute_difference(a,b,a); M c=cyl(2,1,0.5,0.3,-1,2,40); PMP::corefine_and_compute_difference(a,c,a); M d=cyl(2,3,0.5,0.3,-1,2,40); PMP::corefine_and_compute_difference(a,d,a); save(a,"bar3holes.off");}
  { M a=box(0,0,0,2,2,2), b=box(0.5,0.5,-1,1.5,1.5,3); PMP::corefine_and_compute_difference(a,b,a); M c=box(-1,0.5,0.5,3,1.5,1.5); PMP::corefine_and_compute_difference(a,c,a); M d=box(0.5,-1,0.5,1.5,3,1.5); PMP::corefine_and_compute_difference(a,d,a); save(a,"cubeframe.off");}
  { M a=box(0,0,0,1,1,1), b=cyl(2,0.5,0.5,0.2,0.5,6,64); PMP::corefine_and_compute_union(a,b,a); M c=box(0.2,0.2,6,0.8,0.8,6.3); PMP::corefine_and_compute_union(a,c,a); save(a,"hammer.off");}
  { M a=cyl(2,0,0,1,0,0.3,120); for(int k=0;k<12;k++){double t=2*M_PI*k/12; M b=box(-0.08,0.9,-0.1,0.08,1.25,0.4); for(auto v: b.vertices()){P p=b.point(v); b.point(v)=P(p.x()*cos(t)-p.y()*sin(t), p.x()*sin(t)+p.y()*cos(t), p.z());} PMP::corefine_and_compute_union(a,b,a);} M h=cyl(2,0,0,0.3,-1,1,60); PMP::corefine_and_compute_difference(a,h,a); save(a,"gear.off");}
  { M a=box(0,0,0,10,0.2,0.05); M b=box(4.8,-0.8,-0.2,5.2,1.0,0.25); PMP::corefine_and_compute_union(a,b,a); M c=cyl(0,0.1,0.025,0.06,-2,0,24); PMP::corefine_and_compute_union(a,c,a); save(a,"swordlike.off");}
}
