#!/usr/bin/env python3
"""Writes the malformed-input corpus of tests/apps/malformed_corpus_cli_test.cc:
one small file per failure class and format. Run once; the files are committed.
The expected exit code and message of each are in cases.tsv (checked by the test)."""
import gzip, os, struct

D = os.path.dirname(os.path.abspath(__file__))

def put(name, data):
    if isinstance(data, str):
        data = data.encode('latin1')
    with open(os.path.join(D, name), 'wb') as f:
        f.write(data)

IMU_H = 't_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n'
def imu_rows(n, t0=100.0):
    return ''.join(f'{t0 + 0.005 * (k + 1):.3f},0.005,1e-05,-2e-05,3e-05,0.001,0.002,0.049\n' for k in range(n))
GNSS_H = 't_gps_s,lat_deg,lon_deg,h_m,std_e_m,std_n_m,std_u_m,num_sats,quality\n'
def gnss_rows(n, t0=100.0):
    return ''.join(f'{t0 + k:.1f},45.5,-73.5,20,1.5,1.5,3,9,1\n' for k in range(n))
REF_H = 't_gps_s,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,heading_deg,source\n'
def ref_rows(n, t0=100.0):
    return ''.join(f'{t0 + 0.1 * k:.1f},45.5,-73.5,20,0,0,0,0,0,90,reference\n' for k in range(n))
HUGE = 'x' * 200000

# Valid companions.
put('valid_imu.csv', IMU_H + imu_rows(400))
put('valid_gnss.csv', GNSS_H + gnss_rows(3))
put('valid_ref.csv', REF_H + ref_rows(30))
put('valid_schedule.yaml', 'outages:\n  - {start_s: 0.5, end_s: 1.5}\n')

# Project IMU CSV.
put('imu_truncated.csv', (IMU_H + imu_rows(10))[:-18])
put('imu_nan.csv', IMU_H + imu_rows(3) + '100.020,0.005,nan,0,0,0,0,0.049\n')
put('imu_inf.csv', IMU_H + imu_rows(3) + '100.020,0.005,0,0,0,0,0,inf\n')
put('imu_columns.csv', IMU_H + imu_rows(3) + '100.020,0.005,0,0,0,0,0\n')
put('imu_time_backwards.csv', IMU_H + imu_rows(5) + '100.010,0.005,0,0,0,0,0,0.049\n' + imu_rows(3, 100.025))
put('imu_units.csv', IMU_H + imu_rows(3) + '100.020,0.005,5,0,0,0,0,0.049\n')
put('imu_binary.csv', bytes(range(256)) * 4)
put('imu_empty.csv', '')
put('imu_huge_line.csv', IMU_H + imu_rows(3) + HUGE + '\n')
put('imu_huge_line_2mb.csv.gz', gzip.compress((IMU_H + imu_rows(3) + 'y' * (2 << 20) + '\n').encode(), mtime=0))
put('imu_unknown_column.csv', IMU_H.replace('dvel_z_mps', 'dvel_z_mpss') + imu_rows(3))

# Project GNSS CSV.
put('gnss_truncated.csv', GNSS_H + gnss_rows(3) + '103.0,45.5,-73.5,20,1.5,1.5,3,23,')
put('gnss_nan.csv', GNSS_H + gnss_rows(2) + '102.0,nan,-73.5,20,1.5,1.5,3,9,1\n')
put('gnss_columns.csv', GNSS_H + gnss_rows(2) + '102.0,45.5,-73.5,20\n')
put('gnss_time_backwards.csv', GNSS_H + gnss_rows(3) + '101.5,45.5,-73.5,20,1.5,1.5,3,9,1\n')
put('gnss_units.csv', GNSS_H + gnss_rows(2) + '102.0,4530.0,-73.5,20,1.5,1.5,3,9,1\n')
put('gnss_std_zero.csv', GNSS_H + gnss_rows(2) + '102.0,45.5,-73.5,20,0,1.5,3,9,1\n')
put('gnss_binary.csv', b'\x1f\x8b\x08' + bytes(range(200)))
put('gnss_empty.csv', '# only a comment\n')
put('gnss_huge_line.csv', GNSS_H + gnss_rows(2) + HUGE + '\n')

# Trajectory CSV.
put('ref_inf.csv', REF_H + ref_rows(2) + '100.2,45.5,-73.5,20,0,0,0,0,inf,90,reference\n')
put('ref_time_backwards.csv', REF_H + ref_rows(3) + '100.1,45.5,-73.5,20,0,0,0,0,0,90,reference\n')
put('ref_source.csv', REF_H + ref_rows(2) + '100.2,45.5,-73.5,20,0,0,0,0,0,90,kalman\n')
put('ref_partial_triple.csv', REF_H + ref_rows(2) + '100.2,45.5,-73.5,20,0,,0,0,0,90,reference\n')

# RTKLIB .pos.
POS_H = ('%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   '
         'sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n')
def pos_row(sec, h='1601.4740', extra=''):
    return (f'2025/07/08 19:34:{sec:06.3f}   40.096626800 -105.147448300  {h}   1  9   1.2000   '
            f'0.9000   2.5000   0.3000  -0.2000   0.1000   0.00    0.0{extra}\n')
put('pos_columns.pos', POS_H + pos_row(18) + '2025/07/08 19:34:19.000   40.0 -105.1 1601.4 1 9\n')
put('pos_time_backwards.pos', POS_H + pos_row(18) + pos_row(17))
put('pos_units.pos', POS_H + pos_row(18) + pos_row(19, h='1601474.0'))
put('pos_covariance.pos', POS_H + pos_row(18).replace('0.3000  -0.2000', '9.3000  -0.2000'))
put('pos_binary.pos', bytes(range(1, 256)))
put('pos_empty.pos', POS_H)

# NMEA.
def nmea(body):
    x = 0
    for c in body:
        x ^= ord(c)
    return f'${body}*{x:02X}\r\n'
RMC = nmea('GPRMC,101010.00,A,4530.0000,N,07330.0000,W,0.1,,080725,,,A')
GGA = nmea('GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,')
GGA2 = nmea('GPGGA,101011.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,')
put('nmea_checksum.nmea', RMC + GGA + GGA2[:-5] + '00\r\n')
put('nmea_binary.nmea', RMC + GGA + '\xb5\x62\x01\x07\x5c\x00 binary UBX\r\n' + GGA2)
put('nmea_field.nmea', RMC + nmea('GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,2O.0,M,-30.0,M,,'))
put('nmea_units.nmea', RMC + nmea('GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,200000.0,M,-30.0,M,,'))
put('nmea_time_backwards.nmea', RMC + GGA + nmea('GPGGA,101009.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,'))
put('nmea_empty.nmea', '')

# NovAtel ASCII.
def crc(content):
    c = 0
    for ch in content.encode('latin1'):
        v = (c ^ ch) & 0xff
        for _ in range(8):
            v = (v >> 1) ^ 0xEDB88320 if v & 1 else v >> 1
        c = ((c >> 8) & 0x00FFFFFF) ^ v
    return c
def rec(content):
    return f'#{content}*{crc(content):08x}\r\n'
def inspva(sow, lat='51.116827527'):
    return rec(f'INSPVAA,COM1,0,31.0,FINESTEERING,1695,{sow:.3f},02040000,5615,1541;1695,{sow:.3f},'
               f'{lat},-114.037738908,401.191547167,1.5,2.5,-0.25,0.1,0.2,30.0,INS_SOLUTION_GOOD')
GOOD = inspva(100.0) + inspva(100.5)
bad = inspva(101.0)
bad = bad[:60] + ('2' if bad[60] == '1' else '1') + bad[61:]
put('asc_crc.asc', GOOD + bad)
put('asc_truncated.asc', GOOD + inspva(101.0)[:90] + '\r\n')
put('asc_binary.asc', GOOD + '\x00\xff\x10garbage\r\n')
put('asc_time_backwards.asc', GOOD + inspva(99.0))
put('asc_units.asc', GOOD + inspva(101.0, lat='95.1'))
put('asc_empty.asc', '')

# KF-GINS text.
put('kfgins_imu_columns.txt', '100.005 1e-5 0 0 0 0 0.049\n100.010 1e-5 0 0 0 0\n')
put('kfgins_imu_nan.txt', '100.005 1e-5 0 0 0 0 0.049\n100.010 1e-5 0 nan 0 0 0.049\n')
put('kfgins_imu_units.txt', ''.join(f'{100 + 0.005 * k:.3f} 1 0 0 0 0 0.049\n' for k in range(1, 5)))
put('kfgins_truth_week.nav', '2370.5 100 45 -73 10 0 0 0 0 0 0\n')
put('kfgins_truth_columns.nav', '2370 100 45 -73 10 0 0 0 0 0\n')

# drive_0708 CSV + .tag.
tag = b'TIMETAG RTKLIB demo5' + b'\0' * 40 + struct.pack('<IId', 1000, 1752003261, 0.5) + \
    b''.join(struct.pack('<II', t, 0) for t in (100, 2000))
put('valid_drive.tag', tag)
put('drive_middle_line.csv', '0,0,1,0,0,10,1000\n0,0,1,0,x,10,1010\n0,0,1,0,0,10,1020\n')
put('drive_columns.csv', '0,0,1,0,0,10,1000\n0,0,1,0,0,1010\n0,0,1,0,0,10,1020\n')
put('drive_empty.csv', '')
put('drive_tag_truncated.tag', tag[:70])

# Generic column IMU (--format columns, time in column 0).
COL_H = 't,gx,gy,gz,ax,ay,az\n'
put('columns_count.csv', COL_H + '100.00,0.1,0.2,0.3,0,0,1\n100.01,0.1,0.2,0.3,0,0\n')
put('columns_units.csv', COL_H + ''.join(f'{100 + 0.01 * k:.2f},0.1,0.2,0.3,0,0,500\n' for k in range(5)))
put('columns_nan.csv', COL_H + '100.00,0.1,0.2,0.3,0,0,1\n100.01,NaN,0.2,0.3,0,0,1\n')

# YAML: IMU profile, outage schedule, --config, noise model.
put('profile_unknown_key.yaml', 'name: x\ngyro_bias_typo_dph: 3\n')
put('profile_binary.yaml', b'\x00\x01\x02\xff{[')
put('schedule_reversed.yaml', 'outages:\n  - {start_s: 150, end_s: 120}\n')
put('schedule_unknown_key.yaml', 'outages:\n  - {start_s: 120, end_s: 150, lable: tunnel}\n')
put('config_unknown_key.yaml', 'rate: 200\nlodd: [2, 6]\n')
put('config_nested.yaml', 'rate: 200\nlod: [2, [6, 8]]\n')
put('config_sequence_key.yaml', '[rate]: 200\n')
