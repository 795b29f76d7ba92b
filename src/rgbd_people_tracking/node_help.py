"""`--help` for the rospy nodes: their module docstring lists what they subscribe, publish and read
from the parameter server, so `rosrun rgbd_people_tracking NODE --help` prints it and exits 0 before
the node contacts a master (where a plain rospy node would wait for one)."""
import sys


def exit_if_help(module_doc, argv=None):
    """Prints `module_doc` and exits 0 when -h or --help is among the command-line arguments
    (ROS remappings such as `_rate:=10` or `__name:=x` are not looked at)."""
    args = sys.argv[1:] if argv is None else list(argv)[1:]
    if any(arg in ('-h', '--help') for arg in args if ':=' not in arg):
        print(module_doc.strip())
        print('\nROS arguments: NAME:=NEW remaps a topic, _PARAM:=VALUE sets a private parameter.')
        sys.exit(0)
