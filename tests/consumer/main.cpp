// Temporary placeholder: replaced by the library's own consumer check
// (a real solve through the installed mintime headers).
//
// For now it only checks that the installed package provides usable Eigen
// and Ipopt include paths, compile definitions and link libraries.
#include <Eigen/Core>
#include <IpIpoptApplication.hpp>

int main()
{
    Eigen::Vector2d v(1.0, 2.0);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    if (!Ipopt::IsValid(app)) {
        return 1;
    }
    return v.sum() == 3.0 ? 0 : 1;
}
